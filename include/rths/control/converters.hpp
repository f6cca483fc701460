// A/D and D/A converters of the benchmark's PI-P loop (BENCHMARK.md §5).
#pragma once

#include <algorithm>
#include <cmath>

namespace rths {

struct ConverterOptions {
  double range = 3.8;            ///< saturation limit ±range, in the signal's units (m)
  double resolution = 0x1p-18;   ///< quantization step (2⁻¹⁸), same units (> 0)
};

/// Quantize to the nearest multiple of the resolution (halves away from zero).
inline double quantize(double u, double resolution) { return std::round(u / resolution) * resolution; }

/// A/D: clip to ±range, then quantize.
inline double analog_to_digital(double u, const ConverterOptions& o) {
  return quantize(std::clamp(u, -o.range, o.range), o.resolution);
}

/// D/A: quantize, then clip to ±range.
inline double digital_to_analog(double u, const ConverterOptions& o) {
  return std::clamp(quantize(u, o.resolution), -o.range, o.range);
}

}  // namespace rths
