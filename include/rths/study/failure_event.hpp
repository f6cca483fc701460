// A failure event of the study's [reliability] table ("not-ok", "J4 > 20", "force_margin < 0.1")
// and its margin: continuous in the plant where the run is ok, ≤ 0 exactly when the event
// happened. A run's limit-state value is the minimum of its events' margins (docs/model.md §9).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rths/simulation/run_quantity.hpp"
#include "rths/simulation/run_record.hpp"

namespace rths {

struct FailureEvent {
  enum class Kind {
    kNotOk,      ///< "not-ok": force limit, diverged or error. Margin: the force margin of an ok
                 ///< run (how far it is from the force limit); min(force_margin, 0) otherwise
    kThreshold,  ///< "J4 > 20": margin 1 − J/20 (J of a run that did not finish: its force
                 ///< margin, ≤ −1); "force_margin < 0.1": margin force_margin − 0.1
  };
  Kind kind = Kind::kNotOk;
  RunQuantity quantity;  ///< kThreshold
  double value = 0.0;    ///< kThreshold: > 0 for a criterion

  /// As written: "not-ok", "J4 > 20", "force_margin < 0.1".
  std::string text() const;
  /// The event's margin in `run`: > 0 when the event did not happen, ≤ 0 when it did. NaN
  /// values (a margin never recorded) count as −1.
  double margin(const RunRecord& run) const;
};

/// Parses one event; nullopt with `why` (what was expected) otherwise. Criteria take ">" and a
/// positive value, margins "<".
std::optional<FailureEvent> parse_failure_event(std::string_view text, std::string* why);

/// The limit-state value of a run: the smallest of the events' margins (failure when ≤ 0).
double limit_state_value(std::span<const FailureEvent> events, const RunRecord& run);

}  // namespace rths
