// Division by a number fixed for a run, without a division when that gives the same bits.
#pragma once

#include <cmath>

#include "rths/numerics/lanes.hpp"

namespace rths {

/// True when x and 1/x are both powers of two (normal numbers): x·(1/x) is then exact.
inline bool is_exact_power_of_two(double x) {
  int exponent = 0;
  return x > 0.0 && std::isfinite(1.0 / x) && std::frexp(x, &exponent) == 0.5 &&
         std::frexp(1.0 / x, &exponent) == 0.5;
}

/// u / d for a divisor d fixed for a run, for any lane type: for a power of two d (the loop's
/// dt = 2⁻¹², the converters' 2⁻¹⁸) a multiplication by the exact reciprocal — u·2⁻ᵏ and u/2ᵏ are
/// the same correctly rounded value of the same exact number, overflow and underflow included —
/// else the division. A division costs several times a multiplication, and in a batch of vectors
/// its throughput bounds the law (SMC's lead filters divide by τ = dt three times a stage).
class ExactDivisor {
 public:
  explicit ExactDivisor(double d) : d_(d), reciprocal_(1.0 / d), by_reciprocal_(is_exact_power_of_two(d)) {}

  template <class L>
  RTHS_INLINE L divide(const L& u) const {
    return by_reciprocal_ ? u * reciprocal_ : u / d_;
  }
  double divisor() const { return d_; }

 private:
  double d_, reciprocal_;
  bool by_reciprocal_;
};

}  // namespace rths
