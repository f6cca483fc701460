#include "rths/reliability/design_point.hpp"

#include <cmath>
#include <exception>
#include <fmt/core.h>
#include <nlopt.hpp>

#include "rths/reliability/standard_normal.hpp"

namespace rths {
namespace {

/// The search's state for NLopt's callbacks: g evaluated one point at a time, errors kept.
struct Search {
  explicit Search(LimitStateModel& m) : model(m) {}
  LimitStateModel& model;
  double sign = 1.0;  ///< +1: min ‖u‖² s.t. g ≤ 0; −1 (the mean point fails): s.t. g ≥ 0
  std::uint64_t runs = 0;
  std::uint32_t budget = 0;
  std::exception_ptr error;
  double g(const double* x, std::size_t d) {
    if (runs >= budget) throw nlopt::forced_stop();
    double value = 0.0;
    try {
      model.evaluate(std::span<const double>(x, d), std::span<double>(&value, 1));
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
    ++runs;
    return std::isnan(value) ? -sign : value;
  }
};

}  // namespace

bool DesignPointOptions::IsValid(std::string* why) const {
  if (budget < 10) {
    if (why) *why = fmt::format("budget = {}: expected at least 10 evaluations", budget);
    return false;
  }
  if (!(tolerance > 0.0)) {
    if (why) *why = "tolerance must be > 0";
    return false;
  }
  return true;
}

DesignPointResult design_point(LimitStateModel& model, const DesignPointOptions& options) {
  const std::size_t d = model.dimension();
  DesignPointResult r;
  Search s(model);
  s.budget = options.budget;
  std::vector<double> u(d, 0.0);
  const double g0 = s.g(u.data(), d);
  s.sign = g0 > 0.0 ? 1.0 : -1.0;
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(d));
  opt.set_min_objective(
      [](unsigned n, const double* x, double*, void*) {
        double sum = 0.0;
        for (unsigned i = 0; i < n; ++i) sum += x[i] * x[i];
        return sum;
      },
      nullptr);
  // NLopt's constraints are c(u) ≤ 0: g(u) ≤ 0 when the mean point is safe, −g(u) ≤ 0 otherwise.
  opt.add_inequality_constraint(
      [](unsigned n, const double* x, double*, void* self) {
        auto* search = static_cast<Search*>(self);
        return search->sign * search->g(x, n);
      },
      &s, 0.0);
  opt.set_lower_bounds(std::vector<double>(d, -10.0));
  opt.set_upper_bounds(std::vector<double>(d, 10.0));
  opt.set_xtol_rel(options.tolerance);
  opt.set_initial_step(0.5);
  opt.set_maxeval(static_cast<int>(options.budget));
  double f = 0.0;
  nlopt::result how = nlopt::FAILURE;
  try {
    how = opt.optimize(u, f);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
    how = nlopt::ROUNDOFF_LIMITED;
  }
  if (s.error) std::rethrow_exception(s.error);
  r.u = u;
  double norm = 0.0;
  for (double x : u) norm += x * x;
  r.beta = s.sign * std::sqrt(norm);
  r.probability = normal_upper_tail(r.beta);
  r.runs = s.runs;
  r.converged = how == nlopt::XTOL_REACHED || how == nlopt::FTOL_REACHED || how == nlopt::ROUNDOFF_LIMITED;
  // g at u*, for the record (one more evaluation unless the budget is spent).
  if (s.runs < s.budget) r.g = s.g(u.data(), d);
  r.runs = s.runs;
  r.message = r.converged ? "converged" : fmt::format("stopped after {} evaluations (budget {})", s.runs, options.budget);
  return r;
}

}  // namespace rths
