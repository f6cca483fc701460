// Distributions of the uncertain plant parameters, applied by inverse CDF to unit-cube samples
// so that every sampling method (Monte Carlo, Latin hypercube, Sobol) shares one mapping.
#pragma once

#include <string>

namespace rths {

struct Distribution {
  enum class Kind { kFixed, kNormal, kUniform, kTruncatedNormal, kLognormal };
  Kind kind = Kind::kFixed;
  double value = 0.0;  ///< kFixed: the value
  double mean = 0.0;   ///< kNormal, kTruncatedNormal: mean (of the untruncated normal)
  double std = 0.0;    ///< kNormal, kTruncatedNormal: standard deviation (> 0)
  double lower = 0.0;  ///< kUniform, kTruncatedNormal: lower bound
  double upper = 0.0;  ///< kUniform, kTruncatedNormal: upper bound (> lower)
  double mu = 0.0;     ///< kLognormal: mean of ln X
  double sigma = 0.0;  ///< kLognormal: standard deviation of ln X (> 0)

  static Distribution fixed(double v);
  static Distribution normal(double mean, double std);

  /// The value whose CDF is u, for u in (0, 1). A fixed distribution ignores u.
  double quantile(double u) const;
  /// False (with `why`) for out-of-range parameters: std ≤ 0, inverted bounds, non-finite.
  bool IsValid(std::string* why) const;
  /// "normal(3.3, 1.3)" etc., for tables and the results file.
  std::string describe() const;
  bool varies() const { return kind != Kind::kFixed; }
};

}  // namespace rths
