// A finished run's outcome: the one type that carries a run from the loop (simulate() returns
// it as part of SimulationResult) through the journal to the results file.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "rths/simulation/criteria.hpp"

namespace rths {

/// Outcome of a run. Only kOk and kForceLimit runs have criteria.
enum class RunStatus {
  kOk,          ///< finished within the force limit
  kForceLimit,  ///< finished, but the actuator force reached its limit at least once
  kDiverged,    ///< stopped early: a state became non-finite or ran away
  kError,       ///< stopped: the controller threw or the setup was invalid (see message)
};

std::string_view to_string(RunStatus s);

/// The reference of the command margin: the benchmark's D/A converter range ±3.8 (m), the
/// default of ConverterOptions::range (docs/model.md §5).
inline constexpr double kCommandRange_m = 3.8;

/// A graded margin (docs/model.md §9), for a run that reached the end of the motion: 1 −
/// peak/limit up to the limit, limit/peak − 1 beyond it (in (−1, 0]: continuous, with a
/// continuous slope, and decreasing in the peak throughout); for a run that stopped early, −1 −
/// (the share of the motion's ticks it did not simulate), so that every stopped run lies below
/// every finished one and the earlier one has the lower margin. NaN peaks count as at the limit.
double graded_margin(double peak, double limit, std::size_t ticks_done, std::size_t ticks);

/// Everything the journal and the results file keep of one run.
struct RunRecord {
  RunStatus status = RunStatus::kOk;
  std::string message;          ///< why a run stopped (empty when it finished)
  double stop_time_s = 0.0;     ///< time of the last tick simulated, s
  bool force_saturated = false; ///< the actuator force reached ±force_limit_N at some evaluation
  double peak_force_N = 0.0;    ///< max |f| of the actuator state at the ticks, N
  /// The force margin g_force = 1 − max|f|/F_limit over the ticks and RK4's inner stages (the
  /// evaluations the force-limit test watches), graded as graded_margin says; NaN in files
  /// written before margins were recorded.
  double force_margin = 0.0;
  double peak_command_m = 0.0;  ///< max |y_gc| at the ticks, m
  /// g_command = 1 − max|y_gc|/kCommandRange_m, graded as graded_margin says.
  double command_margin = 0.0;
  Criteria criteria;            ///< J1–J9; NaN unless status is kOk or kForceLimit
  /// The linearised loop's stability margin −ln(ρ)/dt of this plant, controller and case
  /// (docs/model.md §13), 1/s: ≤ 0 unstable. For every run whatever its status; NaN where the
  /// analysis failed (the controller threw, no rest state) and in files written before it.
  double stability_margin_per_s = std::numeric_limits<double>::quiet_NaN();
  /// The smallest added command delay that destabilises the linearised loop, ms (0: unstable
  /// already; +inf: none up to 1000 ms); NaN as stability_margin_per_s.
  double delay_margin_ms = std::numeric_limits<double>::quiet_NaN();

  bool finished() const { return status == RunStatus::kOk || status == RunStatus::kForceLimit; }
};

}  // namespace rths
