// Sensor noise of the benchmark (docs/model.md §3): Gaussian white noise on the displacement and
// force sensors, a new value each sample, held over the sample.
#pragma once

#include <Random123/philox.h>
#include <Random123/uniform.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "rths/simulation/lane_math.hpp"
#include "rths/types.hpp"

namespace rths {

/// Identifies one noise realisation. The noise at tick k is a pure function of
/// (seed, stream, k): counter-based (Philox 2×64 keyed by the seed, counter (k, stream), then
/// Box–Muller with rths's own log and sincos, lane_math.hpp), so a run's noise never
/// depends on thread scheduling, and any tick's noise can be computed without the ones before.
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

/// The two Philox 2×64 words of tick k of a noise realisation: key seed, counter (k, stream).
RTHS_INLINE r123::Philox2x64::ctr_type philox_words(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) {
  const r123::Philox2x64::key_type key = {{seed}};
  const r123::Philox2x64::ctr_type counter = {{k, stream}};
  return r123::Philox2x64{}(counter, key);
}

/// Philox 2×64's (seed, counter (k, stream)) words to the two uniforms of tick k, for any lane
/// type (lanes.hpp): Random123's uneg11<double>(w0) (the angle, in [−1, 1]) and u01<double>(w1)
/// (the radius, in (0, 1]) — the word converted to double (as a signed word for the angle),
/// times 2^−63 or 2^−64, plus half of that: the same operations as Random123's, in every lane.
template <class L>
RTHS_INLINE void uniforms_of_words(const LaneWords<L>& w0, const LaneWords<L>& w1, L& angle, L& radius) {
  constexpr double kSigned = 1.0 / (static_cast<double>(INT64_MAX) + 1.0);     // 2^−63
  constexpr double kUnsigned = 1.0 / (static_cast<double>(UINT64_MAX) + 1.0);  // 2^−64
  angle = signed_words_to_lanes<L>(w0) * kSigned + 0.5 * kSigned;
  radius = unsigned_words_to_lanes<L>(w1) * kUnsigned + 0.5 * kUnsigned;
}

class SensorNoise {
 public:
  struct Sample {
    double displacement_m;
    double force_N;
  };

  SensorNoise(const NoiseKey& key, const SensorNoiseOptions& options, double dt_s)
      : key_{{key.seed}},
        stream_(key.stream),
        sigma_x_m_(options.enabled ? std::sqrt(options.displacement_level_m2s / dt_s) : 0.0),
        sigma_f_N_(options.enabled ? std::sqrt(options.force_level_N2s / dt_s) : 0.0),
        enabled_(options.enabled) {}

  double displacement_sigma_m() const { return sigma_x_m_; }
  double force_sigma_N() const { return sigma_f_N_; }

  /// The two uniforms of tick k: v in [−1, 1] (the angle, Random123's uneg11) and u in (0, 1]
  /// (the radius, u01), from Philox 2×64.
  struct Uniforms {
    double angle, radius;
  };
  RTHS_INLINE Uniforms uniforms_at_tick(std::uint64_t k) const {
    const auto words = philox_words(key_[0], stream_, k);
    Uniforms u{};
    uniforms_of_words<double>(words[0], words[1], u.angle, u.radius);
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
  std::uint64_t seed() const { return key_[0]; }
  std::uint64_t stream() const { return stream_; }

 private:
  r123::Philox2x64::key_type key_;  // the seed
  std::uint64_t stream_;            // second counter word
  double sigma_x_m_;
  double sigma_f_N_;
  bool enabled_;
};

}  // namespace rths
