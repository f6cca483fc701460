// A/D and D/A converters of the benchmark's PI-P loop (BENCHMARK.md §5).
#pragma once

#include "rths/simulation/lanes.hpp"

namespace rths {

struct ConverterOptions {
  double range = 3.8;            ///< saturation limit ±range, in the signal's units (m)
  double resolution = 0x1p-18;   ///< quantization step (2⁻¹⁸), same units (> 0)
};

/// Quantize to the nearest multiple of the resolution (halves away from zero). Generic over the
/// lane type (rths/simulation/lanes.hpp).
template <class L>
RTHS_INLINE L quantize(const L& u, double resolution) {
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
