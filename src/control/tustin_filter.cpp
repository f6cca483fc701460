#include "rths/control/tustin_filter.hpp"

#include <stdexcept>

namespace rths {

TustinFilter::TustinFilter(double b1, double b0, double a1, double a0, double dt_s) {
  const double c = 2.0 / dt_s;
  const double den = a1 * c + a0;
  if (den == 0.0) throw std::invalid_argument("TustinFilter: a1*(2/dt) + a0 is zero");
  n0_ = (b1 * c + b0) / den;
  n1_ = (b0 - b1 * c) / den;
  d1_ = (a0 - a1 * c) / den;
}

}  // namespace rths
