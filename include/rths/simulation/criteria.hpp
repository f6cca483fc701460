// The benchmark's evaluation criteria J1–J9 (docs/model.md §7).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace rths {

inline constexpr int kNumCriteria = 9;

/// One evaluation criterion, declared once (docs/model.md §7): the loop computes them in this
/// order, the results file stores them so, and tables, objectives, thresholds and docs read
/// their names, units and groups from here.
struct CriterionInfo {
  std::string_view name;      ///< "J1" .. "J9"
  std::string_view unit;      ///< "ms" or "%"
  int floor = 1;              ///< the floor it concerns (1: the specimen's DOF)
  std::string_view compares;  ///< which signals: "x_meas vs x_t"
  std::string_view measures;  ///< what it measures, one line
  /// The papers' split: group 0 (J1–J5, floor 1: tracking and accuracy) or 1 (J6–J9, floors 2, 3).
  int paper_group = 0;
};

/// J1 … J9, in the order of Criteria::j.
const std::array<CriterionInfo, kNumCriteria>& criteria_schema();
/// The index (0-based) of the criterion named `name` ("J4", "j4", "J10" for a future J10: any
/// number of digits), or std::nullopt.
std::optional<int> parse_criterion(std::string_view name);
/// "J1 ... J9", for messages.
std::string criterion_range_text();
/// "J1-J9", for help texts and descriptions.
std::string criteria_span_text();
/// "J1 ms, J2-J9 %": the units, runs of one unit joined.
std::string criteria_units_text();
/// "J4 (%)", "J1 (ms)".
std::string criterion_label(int index);
/// "$J_{4}$ (\%)", "$J_{1}$ (ms)".
std::string criterion_latex(int index);

/// J[0] = J1 (ms), J[1..8] = J2..J9 (%): criteria_schema() says each one's unit.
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
