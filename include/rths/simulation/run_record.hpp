// A finished run's outcome: the one type that carries a run from the loop (simulate() returns
// it as part of SimulationResult) through the journal to the results file.
#pragma once

#include <cstddef>
#include <cstdint>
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

/// How a run's stability margins were obtained (docs/model.md §13): 0 (exact) or the sum of
/// flags; one value per run, since the analysis finds a law's non-smoothness per plant.
namespace margin_basis {
inline constexpr std::uint8_t kExact = 0;       ///< a linear law: the map is exact (PI-P, blocks)
inline constexpr std::uint8_t kLinearised = 1;  ///< a smooth nonlinear law, linearised at rest
inline constexpr std::uint8_t kNonSmooth = 2;   ///< a law not differentiable at rest (SMC, NSMC, ASMC)
inline constexpr std::uint8_t kFrozen = 4;      ///< adaptive parameters held at their initial values (AMB, ASMC)
inline constexpr std::uint8_t kUnknown = 255;   ///< no analysis: it failed, or a file before version 5
}  // namespace margin_basis

/// "exact", "linearised", "non-smooth", "frozen", "non-smooth+frozen", ... or "unknown".
std::string margin_basis_text(std::uint8_t basis);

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
  /// How the two margins above were obtained (margin_basis flags; kUnknown without them).
  std::uint8_t margin_basis = margin_basis::kUnknown;
  /// The added command delay this run tolerates by simulation (rths/stability/delay_tolerance.hpp),
  /// ms: the largest whole-tick delay with which the same run still finishes ok; −dt (one tick
  /// below 0) when the run is not ok without added delay; the cap when it is ok with the cap
  /// (delay_tolerance_capped). NaN when not computed ([stability] delay_tolerance = false, the
  /// default) and in files before version 5.
  double delay_tolerance_ms = std::numeric_limits<double>::quiet_NaN();
  bool delay_tolerance_capped = false;  ///< ok with the cap: the tolerance is at least delay_tolerance_ms

  bool finished() const { return status == RunStatus::kOk || status == RunStatus::kForceLimit; }
};

}  // namespace rths
