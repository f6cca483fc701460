// Plain Monte Carlo in standard normal space: P_f = failures / N with its exact Clopper–Pearson
// interval (and, without a failure, the one-sided 95 % bound that zero failures in N give).
#pragma once

#include <cstdint>
#include <string>

#include "rths/reliability/limit_state_model.hpp"

namespace rths {

struct MonteCarloOptions {
  std::uint64_t samples = 10000;  ///< N, ≥ 1
  std::uint64_t seed = 1;         ///< the points are a pure function of (seed, index)
  std::size_t batch = 4096;       ///< points per call of the model (memory, not results)
  bool IsValid(std::string* why) const;
};

struct MonteCarloResult {
  std::uint64_t runs = 0, failures = 0;
  double probability = 0.0;       ///< failures / runs
  double cov = 0.0;               ///< sqrt((1 − P)/(N P)); NaN without a failure
  double ci95_low = 0.0, ci95_high = 0.0;  ///< two-sided exact 95 % interval
  double upper95 = 0.0;           ///< one-sided exact 95 % upper bound (3.0/N for 0 of N, about)
};

MonteCarloResult monte_carlo(LimitStateModel& model, const MonteCarloOptions& options);

}  // namespace rths
