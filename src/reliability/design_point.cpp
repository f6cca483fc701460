#include "rths/error.hpp"
#include "rths/reliability/design_point.hpp"

#include <cmath>
#include <fmt/core.h>

#include "rths/reliability/standard_normal.hpp"

namespace rths {
namespace {

double norm_of(const std::vector<double>& u) {
  double s = 0.0;
  for (double x : u) s += x * x;
  return std::sqrt(s);
}

}  // namespace

bool DesignPointOptions::IsValid(std::string* why) const {
  if (budget < 10) {
    if (why) *why = fmt::format("budget = {}: expected at least 10 evaluations", budget);
    return false;
  }
  if (!(tolerance > 0.0) || !(step > 0.0)) {
    if (why) *why = "tolerance and step must be > 0";
    return false;
  }
  if (!(min_step > 0.0 && min_step <= step)) {
    if (why) *why = fmt::format("min_step = {}: expected 0 < min_step <= step = {}", min_step, step);
    return false;
  }
  return true;
}

DesignPointResult design_point(LimitStateModel& model, const DesignPointOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("the design point (FORM): " + why);
  const std::size_t d = model.dimension();
  DesignPointResult r;
  std::vector<double> u(d, 0.0), points((2 * d + 1) * d), g(2 * d + 1);
  double h = options.step;
  std::vector<double> best;
  double best_norm = INFINITY, best_g = NAN;
  double g_origin = NAN;
  for (;;) {
    if (r.runs + 2 * d + 1 > options.budget) {
      r.message = fmt::format("stopped after {} evaluations (budget {})", r.runs, options.budget);
      break;
    }
    // g at u and at u ± h e_k, in one call: the central-difference gradient.
    for (std::size_t i = 0; i <= 2 * d; ++i) {
      for (std::size_t k = 0; k < d; ++k) {
        const double offset = i == 0 ? 0.0 : (i == k + 1 ? h : (i == d + k + 1 ? -h : 0.0));
        points[i * d + k] = u[k] + offset;
      }
    }
    model.evaluate(points, g);
    r.runs += 2 * d + 1;
    for (double& v : g) v = limit_state_or_failure(v);  // a run without a margin failed
    if (std::isnan(g_origin)) g_origin = g[0];
    const double side = g_origin > 0.0 ? 1.0 : -1.0;  // the origin's side; u* is on the other
    for (std::size_t i = 0; i <= 2 * d; ++i) {  // the nearest point found across the limit state
      if (side * g[i] > 0.0) continue;
      std::vector<double> p(points.begin() + static_cast<long>(i * d), points.begin() + static_cast<long>((i + 1) * d));
      if (norm_of(p) < best_norm) {
        best_norm = norm_of(p);
        best = p;
        best_g = g[i];
      }
    }
    std::vector<double> grad(d);
    double grad2 = 0.0, grad_u = 0.0;
    for (std::size_t k = 0; k < d; ++k) {
      grad[k] = (g[k + 1] - g[d + k + 1]) / (2.0 * h);
      grad2 += grad[k] * grad[k];
      grad_u += grad[k] * u[k];
    }
    if (!(grad2 > 0.0)) {
      r.message = "the limit state does not change near the current point (zero gradient)";
      break;
    }
    // HL-RF: the point of the linearised limit state nearest the origin; steps limited to 1.
    std::vector<double> next(d);
    for (std::size_t k = 0; k < d; ++k) next[k] = (grad_u - g[0]) / grad2 * grad[k];
    double move = 0.0;
    for (std::size_t k = 0; k < d; ++k) move += (next[k] - u[k]) * (next[k] - u[k]);
    move = std::sqrt(move);
    if (move > 1.0) {
      for (std::size_t k = 0; k < d; ++k) next[k] = u[k] + (next[k] - u[k]) / move;
    }
    u = next;
    const bool settled = move < options.tolerance * std::max(1.0, norm_of(u));
    if (settled && h > options.min_step) {  // settled with this step: a finer gradient from here
      h = std::max(options.min_step, 0.5 * h);
      continue;
    }
    if (move < 0.05 && h > options.min_step) h = std::max(options.min_step, 0.5 * h);
    if (settled && std::fabs(g[0]) <= 1e-3 * std::max(1e-12, std::fabs(g_origin))) {
      // Converged: the last evaluated point is on the limit state (to the tolerance).
      best.assign(points.begin(), points.begin() + static_cast<long>(d));
      best_norm = norm_of(best);
      best_g = g[0];
      r.converged = true;
      r.message = fmt::format("converged after {} evaluations", r.runs);
      break;
    }
  }
  if (best.empty()) {
    r.u = u;
    r.beta = r.probability = r.g = NAN;
    r.converged = false;
    r.message = fmt::format("no point on the failure side found in {} evaluations", r.runs);
    return r;
  }
  r.u = best;
  r.g = best_g;
  r.beta = (g_origin > 0.0 ? 1.0 : -1.0) * best_norm;
  r.probability = normal_upper_tail(r.beta);
  return r;
}

}  // namespace rths
