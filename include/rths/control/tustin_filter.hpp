// A first-order continuous transfer function discretised by Tustin's rule
// s = (2/dt)(z − 1)/(z + 1), run in transposed direct form II with one state.
#pragma once

#include "rths/numerics/lanes.hpp"

#include <string>

namespace rths {

/// G(s) = (b1 s + b0)/(a1 s + a0) → y_k = n0 u_k + w_{k−1},  w_k = n1 u_k − d1 y_k.
class TustinFilter {
 public:
  TustinFilter() = default;
  /// Throws std::invalid_argument when a1·(2/dt) + a0 = 0 (no proper discretisation).
  TustinFilter(double b1, double b0, double a1, double a0, double dt_s);

  /// One step: input u_k and the state w_{k−1}; returns y_k and updates the state to w_k.
  /// Generic over the lane type (rths/numerics/lanes.hpp).
  template <class L>
  RTHS_INLINE L step(const L& u, L& state) const {
    const L y = n0_ * u + state;
    state = n1_ * u - d1_ * y;
    return y;
  }

  double n0() const { return n0_; }
  double n1() const { return n1_; }
  double d1() const { return d1_; }

 private:
  double n0_ = 0.0, n1_ = 0.0, d1_ = 0.0;
};

}  // namespace rths
