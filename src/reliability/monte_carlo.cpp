#include "rths/error.hpp"
#include "rths/reliability/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "rths/reliability/standard_normal.hpp"
#include "rths/stats/counter_random.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {

bool MonteCarloOptions::IsValid(std::string* why) const {
  if (samples == 0) {
    if (why) *why = "samples = 0: expected at least 1";
    return false;
  }
  if (batch == 0) {
    if (why) *why = "batch = 0: expected at least 1";
    return false;
  }
  return true;
}

MonteCarloResult monte_carlo(LimitStateModel& model, const MonteCarloOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("Monte Carlo: " + why);
  const std::size_t d = model.dimension();
  const std::uint64_t key = stream_key(options.seed, "monte-carlo:points");
  MonteCarloResult r;
  std::vector<double> u, g;
  for (std::uint64_t first = 0; first < options.samples; first += options.batch) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(options.batch, options.samples - first));
    u.resize(n * d);
    g.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < d; ++k) u[i * d + k] = counter_normal(key, first + i, k);
    }
    model.evaluate(u, g);
    for (double v : g) r.failures += !(v > 0.0);  // NaN counts as a failure
    r.runs += n;
  }
  r.probability = static_cast<double>(r.failures) / static_cast<double>(r.runs);
  r.cov = r.failures ? std::sqrt((1.0 - r.probability) / (static_cast<double>(r.runs) * r.probability)) : std::nan("");
  const auto ci = clopper_pearson_interval(r.failures, r.runs);
  r.ci95_low = ci.low;
  r.ci95_high = ci.high;
  r.upper95 = clopper_pearson_upper(r.failures, r.runs);
  return r;
}

}  // namespace rths
