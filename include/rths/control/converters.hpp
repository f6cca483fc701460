// A/D and D/A converters of the benchmark's PI-P loop (BENCHMARK.md §5).
#pragma once

#include <cmath>

#include "rths/simulation/lanes.hpp"

namespace rths {

struct ConverterOptions {
  double range = 3.8;            ///< saturation limit ±range, in the signal's units (m)
  double resolution = 0x1p-18;   ///< quantization step (2⁻¹⁸), same units (> 0)
};

/// True when x is a power of two whose reciprocal is exact too: then u / x and u · (1/x) are the
/// same exact scaling of u, rounded alike, for every u.
inline bool is_exact_power_of_two(double x) {
  int exponent = 0;
  return x > 0.0 && std::isfinite(1.0 / x) && std::frexp(x, &exponent) == 0.5 &&
         std::frexp(1.0 / x, &exponent) == 0.5;
}

/// Quantize to the nearest multiple of the resolution (halves away from zero). Generic over the
/// lane type (rths/simulation/lanes.hpp). For a power-of-two resolution (the benchmark's 2⁻¹⁸)
/// u / resolution is computed as a multiplication by the exact reciprocal, with the same bits
/// and without a division, which would sit in the PI-P law's chain of operations four times a
/// tick.
template <class L>
RTHS_INLINE L quantize(const L& u, double resolution) {
  if (is_exact_power_of_two(resolution)) return round_half_away(u * (1.0 / resolution)) * resolution;
  return round_half_away(u / resolution) * resolution;
}

/// A/D: clip to ±range, then quantize.
template <class L>
RTHS_INLINE L analog_to_digital(const L& u, const ConverterOptions& o) {
  return quantize(clamp_between(u, L(-o.range), L(o.range)), o.resolution);
}

/// D/A: quantize, then clip to ±range.
template <class L>
RTHS_INLINE L digital_to_analog(const L& u, const ConverterOptions& o) {
  return clamp_between(quantize(u, o.resolution), L(-o.range), L(o.range));
}

}  // namespace rths
