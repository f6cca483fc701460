// Sensor noise of the benchmark (docs/model.md §3): Gaussian white noise on the displacement and
// force sensors, a new value each sample, held over the sample.
#pragma once

#include <Random123/philox.h>
#include <Random123/uniform.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "rths/numerics/lane_math.hpp"
#include "rths/types.hpp"

namespace rths {

/// Identifies one noise realisation. The noise at tick k is a pure function of
/// (seed, stream, k): counter-based (Philox 4×32 keyed by the seed, counter (k div 2, stream),
/// two ticks per counter, then Box–Muller with rths's own log and sincos, lane_math.hpp), so a
/// run's noise never depends on thread scheduling, and any tick's noise can be computed without
/// the ones before (docs/model.md §10).
struct NoiseKey {
  std::uint64_t seed = 0;    ///< the study's (or `--seed`'s) seed
  std::uint64_t stream = 0;  ///< which realisation: campaigns derive it from (sample, case, motion)
};

struct SensorNoiseOptions {
  /// Displacement noise power spectral level, m²·s: variance = level/dt (2.56e-10 m² at 4096 Hz).
  double displacement_level_m2s = 6.25e-14;
  /// Force noise level, N²·s: variance = level/dt (σ ≈ 2.18 N at 4096 Hz).
  double force_level_N2s = 1.16e-3;
  /// False disables both noises (for tests and noise-free studies).
  bool enabled = true;
};

/// The four Philox 4×32 (10 rounds) words of the tick pair p = k div 2: key (seed mod 2³²,
/// seed div 2³²), counter (p mod 2³², p div 2³², stream mod 2³², stream div 2³²). Words 0 and 1
/// are tick 2p's (angle, radius), words 2 and 3 tick 2p + 1's.
RTHS_INLINE r123::Philox4x32::ctr_type philox_pair_words(std::uint64_t seed, std::uint64_t stream, std::uint64_t p) {
  const r123::Philox4x32::key_type key = {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const r123::Philox4x32::ctr_type counter = {{static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p >> 32),
                                               static_cast<std::uint32_t>(stream),
                                               static_cast<std::uint32_t>(stream >> 32)}};
  return r123::Philox4x32{}(counter, key);
}

/// Tick k's two 32-bit words (held in 64-bit words): the angle's and the radius's.
struct TickWords {
  std::uint64_t angle, radius;
};
RTHS_INLINE TickWords tick_words(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) {
  const auto w = philox_pair_words(seed, stream, k >> 1);
  return (k & 1) ? TickWords{w[2], w[3]} : TickWords{w[0], w[1]};
}

/// Tick k's 32-bit words w0, w1 to its two uniforms, for any lane type (lanes.hpp):
///   angle  v = w0·2⁻³¹ − 1 + 2⁻³²  in [−1 + 2⁻³², 1 − 2⁻³²], steps of 2⁻³¹
///   radius u = w1·2⁻³² + 2⁻³³      in [2⁻³³, 1 − 2⁻³³], steps of 2⁻³²
/// Both exact (no rounding), symmetric about 0 and ½. The smallest radius bounds the normals at
/// √(−2 ln 2⁻³³) = 6.77σ, beyond which the normal law has 1.3e-11 of its mass (docs/model.md §10).
template <class L>
RTHS_INLINE void uniforms_of_words(const LaneWords<L>& w0, const LaneWords<L>& w1, L& angle, L& radius) {
  constexpr double k2m31 = 1.0 / 2147483648.0;        // 2⁻³¹
  constexpr double k2m32 = 0.5 * k2m31;               // 2⁻³²
  constexpr double k2m33 = 0.5 * k2m32;               // 2⁻³³
  angle = small_words_to_lanes<L>(w0) * k2m31 + (k2m32 - 1.0);
  radius = small_words_to_lanes<L>(w1) * k2m32 + k2m33;
}

class SensorNoise {
 public:
  struct Sample {
    double displacement_m;
    double force_N;
  };

  SensorNoise(const NoiseKey& key, const SensorNoiseOptions& options, double dt_s)
      : seed_(key.seed),
        stream_(key.stream),
        sigma_x_m_(options.enabled ? std::sqrt(options.displacement_level_m2s / dt_s) : 0.0),
        sigma_f_N_(options.enabled ? std::sqrt(options.force_level_N2s / dt_s) : 0.0),
        enabled_(options.enabled) {}

  double displacement_sigma_m() const { return sigma_x_m_; }
  double force_sigma_N() const { return sigma_f_N_; }

  /// The two uniforms of tick k: v in (−1, 1) (the angle) and u in (0, 1) (the radius), from
  /// Philox 4×32 (uniforms_of_words).
  struct Uniforms {
    double angle, radius;
  };
  RTHS_INLINE Uniforms uniforms_at_tick(std::uint64_t k) const {
    const TickWords words = tick_words(seed_, stream_, k);
    Uniforms u{};
    uniforms_of_words<double>(words.angle, words.radius, u.angle, u.radius);
    return u;
  }

  /// Noise values for tick k.
  Sample at_tick(std::uint64_t k) const {
    if (!enabled_) return {0.0, 0.0};
    const Uniforms u = uniforms_at_tick(k);
    double x = 0.0, y = 0.0;
    box_muller(u.angle, u.radius, x, y);
    return {sigma_x_m_ * x, sigma_f_N_ * y};
  }

  /// The most ticks at_ticks computes in one call.
  static constexpr std::size_t kMaxTicksAtOnce = 64;

  /// Noise values of ticks k0 .. k0 + count − 1 (count ≤ kMaxTicksAtOnce) at once:
  /// displacement_m[j], force_N[j] = at_tick(k0 + j), the same bits, computed 8 ticks at a time in
  /// the lanes of the batched kernel's vector code (dispatched like the batch; a run's ticks are
  /// data-parallel in its noise). Both arrays hold kMaxTicksAtOnce values: those past count are
  /// written too, and are to be ignored. Throws InputError when RTHS_SIMD_TARGET names no usable
  /// target (as the batched kernel does).
  void at_ticks(std::uint64_t k0, std::size_t count, double* displacement_m, double* force_N) const;

  bool enabled() const { return enabled_; }
  std::uint64_t seed() const { return seed_; }
  std::uint64_t stream() const { return stream_; }

 private:
  std::uint64_t seed_;    // the key
  std::uint64_t stream_;  // the counter's upper half
  double sigma_x_m_;
  double sigma_f_N_;
  bool enabled_;
};

}  // namespace rths
