// The standard normal space of the reliability estimators: Φ, Φ⁻¹ (Boost.Math) and normal
// variates that are a pure function of (seed, a, b) (stats/counter_random.hpp), so an estimate
// depends on its seed alone, never on threads or batches.
#pragma once

#include <cstdint>

namespace rths {

/// Φ(x), the standard normal CDF.
double normal_cdf(double x);
/// Φ(−x) computed without cancellation (the upper tail), for failure probabilities Φ(−β).
double normal_upper_tail(double x);
/// Φ⁻¹(p) for p in (0, 1).
double normal_quantile(double p);
/// A standard normal variate from (seed, a, b): Φ⁻¹ of counter_uniform(seed, a, b).
double counter_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

}  // namespace rths
