// The benchmark's evaluation criteria J1–J9 (docs/model.md §7).
#pragma once

#include <array>
#include <span>

namespace rths {

inline constexpr int kNumCriteria = 9;

/// J[0] = J1 (ms), J[1..8] = J2..J9 (%).
struct Criteria {
  std::array<double, kNumCriteria> j{};
  double& operator[](int i) { return j[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return j[static_cast<std::size_t>(i)]; }
};

/// Signals over the whole run, one value per tick, all the same length (≥ 2, > max lag).
struct CriteriaSignals {
  std::span<const double> target_m;       ///< x_t: numerical x1
  std::span<const double> tracking_m;     ///< x_meas: x_m, or a controller's estimate
  std::span<const double> numerical2_m;   ///< numerical x2
  std::span<const double> numerical3_m;   ///< numerical x3
  std::span<const double> reference1_m;   ///< x_r1..x_r3
  std::span<const double> reference2_m;
  std::span<const double> reference3_m;
};

/// The largest lag J1 searches, ticks (49 ticks ≈ 12 ms at 4096 Hz).
inline constexpr int kMaxCorrelationLag = 49;

/// Lag ℓ in 0..max_lag maximising the Pearson correlation of tracking[ℓ..] with target[..N−ℓ].
int best_correlation_lag(std::span<const double> target, std::span<const double> tracking,
                         int max_lag = kMaxCorrelationLag);

/// 100·std(a − b)/std(b), std with N − 1 and mean removed.
double nrms_error_percent(std::span<const double> a, std::span<const double> b);
/// 100·max|a − b|/max|b|.
double peak_error_percent(std::span<const double> a, std::span<const double> b);

/// J1 = round(10000·ℓ·dt)/10 ms; J2, J3 tracking vs target; J4, J5 tracking vs x_r1;
/// J6, J7 NRMS of numerical x2, x3 vs reference; J8, J9 peak of the same.
/// Throws std::invalid_argument for mismatched or too-short signals.
Criteria compute_criteria(const CriteriaSignals& s, double dt_s);

}  // namespace rths
