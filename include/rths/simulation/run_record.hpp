// A finished run's outcome: the one type that carries a run from the loop (simulate() returns
// it as part of SimulationResult) through the journal to the results file.
#pragma once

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

/// Everything the journal and the results file keep of one run.
struct RunRecord {
  RunStatus status = RunStatus::kOk;
  std::string message;          ///< why a run stopped (empty when it finished)
  double stop_time_s = 0.0;     ///< time of the last tick simulated, s
  bool force_saturated = false; ///< the actuator force reached ±force_limit_N at some evaluation
  double peak_force_N = 0.0;    ///< max |f| of the actuator state at the ticks, N
  Criteria criteria;            ///< J1–J9; NaN unless status is kOk or kForceLimit

  bool finished() const { return status == RunStatus::kOk || status == RunStatus::kForceLimit; }
};

}  // namespace rths
