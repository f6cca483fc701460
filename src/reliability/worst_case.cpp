#include "rths/error.hpp"
#include "rths/reliability/worst_case.hpp"

#include <cmath>
#include <exception>
#include <fmt/core.h>
#include <limits>
#include <nlopt.hpp>

namespace rths {
namespace {

struct Search {
  explicit Search(LimitStateModel& m) : model(m) {}
  LimitStateModel& model;
  std::uint64_t runs = 0, limit = 0;
  std::vector<double> best;
  double best_g = std::numeric_limits<double>::infinity();
  std::exception_ptr error;
  double g(const double* x, std::size_t d) {
    if (runs >= limit) throw nlopt::forced_stop();
    double value = 0.0;
    try {
      model.evaluate(std::span<const double>(x, d), std::span<double>(&value, 1));
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
    ++runs;
    value = limit_state_or_failure(value);  // a run without a margin failed
    if (value < best_g) {
      best_g = value;
      best.assign(x, x + d);
    }
    return value;
  }
};

void minimise(nlopt::algorithm algorithm, Search& s, std::size_t d, double a, std::vector<double> start) {
  nlopt::opt opt(algorithm, static_cast<unsigned>(d));
  opt.set_lower_bounds(std::vector<double>(d, -a));
  opt.set_upper_bounds(std::vector<double>(d, a));
  opt.set_min_objective(
      [](unsigned n, const double* x, double*, void* self) { return static_cast<Search*>(self)->g(x, n); }, &s);
  opt.set_maxeval(static_cast<int>(s.limit - s.runs + 1));
  opt.set_xtol_abs(1e-6);
  double f = 0.0;
  try {
    opt.optimize(start, f);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  }
  if (s.error) std::rethrow_exception(s.error);
}

}  // namespace

bool WorstCaseOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (!(half_width > 0.0) || !std::isfinite(half_width)) return fail(fmt::format("box half-width {} must be > 0", half_width));
  if (budget < 20) return fail(fmt::format("budget = {}: expected at least 20 evaluations", budget));
  if (!(global_share > 0.0 && global_share < 1.0)) return fail("global_share must be in (0, 1)");
  return true;
}

WorstCaseResult worst_case(LimitStateModel& model, const WorstCaseOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("the worst case: " + why);
  const std::size_t d = model.dimension();
  Search s(model);
  s.limit = static_cast<std::uint64_t>(std::llround(options.global_share * options.budget));
  minimise(nlopt::GN_DIRECT_L, s, d, options.half_width, std::vector<double>(d, 0.0));
  s.limit = options.budget;
  if (!s.best.empty() && s.runs < s.limit) minimise(nlopt::LN_BOBYQA, s, d, options.half_width, s.best);
  WorstCaseResult r;
  r.u = s.best;
  r.g = s.best_g;
  r.runs = s.runs;
  return r;
}

}  // namespace rths
