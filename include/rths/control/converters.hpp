// A/D and D/A converters of the benchmark's PI-P loop (docs/model.md §5).
#pragma once

#include <cmath>

#include "rths/numerics/exact_divisor.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

struct ConverterOptions {
  double range = 3.8;            ///< saturation limit ±range, in the signal's units (m)
  double resolution = 0x1p-18;   ///< quantization step (2⁻¹⁸), same units (> 0)
};

/// Converters the linear stability analysis runs a controller with: no saturation (range 1e300)
/// and a quantum of 2⁻⁶⁰ m, below the rounding of any signal larger than 2⁻⁸ m (the analysis
/// perturbs by unit amounts), so that the law is linear to a double's precision.
inline ConverterOptions ideal_converters() { return ConverterOptions{1e300, 0x1p-60}; }

/// The A/D and D/A converters of one controller, ready to run (the options checked for a
/// power-of-two resolution once). Generic over the lane type (rths/numerics/lanes.hpp).
class Converter {
 public:
  explicit Converter(const ConverterOptions& o = {})
      : range_(o.range), resolution_(o.resolution), step_(o.resolution) {}

  /// The nearest multiple of the resolution (halves away from zero). For a power-of-two
  /// resolution (the benchmark's 2⁻¹⁸) u / resolution is a multiplication by the exact
  /// reciprocal (ExactDivisor): the same bits without a division, which would sit in the PI-P
  /// law's chain of operations four times a tick.
  template <class L>
  RTHS_INLINE L quantize(const L& u) const {
    return round_half_away(step_.divide(u)) * resolution_;
  }
  /// A/D: clip to ±range, then quantize.
  template <class L>
  RTHS_INLINE L analog_to_digital(const L& u) const {
    return quantize(clamp_between(u, L(-range_), L(range_)));
  }
  /// D/A: quantize, then clip to ±range.
  template <class L>
  RTHS_INLINE L digital_to_analog(const L& u) const {
    return clamp_between(quantize(u), L(-range_), L(range_));
  }

 private:
  double range_, resolution_;
  ExactDivisor step_;  // u / resolution
};

/// One-off forms (each builds the Converter).
template <class L>
L analog_to_digital(const L& u, const ConverterOptions& o) {
  return Converter(o).analog_to_digital(u);
}
template <class L>
L digital_to_analog(const L& u, const ConverterOptions& o) {
  return Converter(o).digital_to_analog(u);
}

}  // namespace rths
