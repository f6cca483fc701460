// A failure event of the study's [reliability] table ("not-ok", "unstable", "J4 > 20",
// "force_margin < 0.1", "delay_margin_ms < 1") and its margin: continuous in the plant where the
// run is ok, ≤ 0 exactly when the event happened. A run's limit-state value is the minimum of
// its events' margins (docs/model.md §9, §13).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rths/simulation/run_quantity.hpp"
#include "rths/simulation/run_record.hpp"

namespace rths {

/// The delay margin that grades the approach to instability as a margin of 1 (ms): an ok run
/// whose loop would lose stability with 1 ms more command delay has stability grade 0.1.
inline constexpr double kStabilityGradeDelay_ms = 10.0;

/// How far a plant's linearised loop is from instability, as a margin (docs/model.md §13):
/// delay_margin_ms / kStabilityGradeDelay_ms while it is stable (it goes to 0 at the stability
/// boundary, where the delay margin vanishes), stability_margin (1/s) when it is unstable (≤ 0);
/// NaN when the run has no stability margins.
double stability_grade(const RunRecord& run);

/// The stability term of an ok run's "not-ok" margin, ε = kNotOkStabilityFloor: ε + s for a
/// stable loop (s = stability_grade ≥ 0), ε / (1 − s/ε) for an unstable one that still finished
/// ok (s < 0): positive everywhere (the run did not fail), continuous and increasing in s with a
/// continuous slope (value ε, slope 1 at the boundary), so that plants just past the stability
/// boundary grade below their stable neighbours, not above them.
inline constexpr double kNotOkStabilityFloor = 1e-3;
double not_ok_stability_term(double grade);

struct FailureEvent {
  enum class Kind {
    kNotOk,      ///< "not-ok": force limit, diverged or error. Margin of an ok run: the smaller of
                 ///< its force margin (how far from the force limit) and not_ok_stability_term of
                 ///< its stability grade (how far from instability, > 0 even when the linearised
                 ///< loop is unstable but the run finished ok); min(force_margin, 0) otherwise
    kUnstable,   ///< "unstable": stability_margin ≤ 0. Margin: the stability grade
    kThreshold,  ///< "J4 > 20": margin 1 − J/20 (J of a run that did not finish: its force
                 ///< margin, ≤ −1); "force_margin < 0.1": margin force_margin − 0.1
  };
  Kind kind = Kind::kNotOk;
  RunQuantity quantity;  ///< kThreshold
  double value = 0.0;    ///< kThreshold: > 0 for a criterion

  /// As written: "not-ok", "unstable", "J4 > 20", "force_margin < 0.1".
  std::string text() const;
  /// The event's margin in `run`: > 0 when the event did not happen, ≤ 0 when it did. NaN
  /// values (a margin never recorded) count as −1.
  double margin(const RunRecord& run) const;
};

/// Parses one event; nullopt with `why` (what was expected) otherwise. Criteria take ">" and a
/// positive value, margins "<".
std::optional<FailureEvent> parse_failure_event(std::string_view text, std::string* why);

/// True when an event reads the linearised loop's margins ("unstable", stability_margin or
/// delay_margin_ms thresholds; "not-ok" uses them only when they are there).
bool needs_stability_margins(std::span<const FailureEvent> events);
/// True when an event reads delay_tolerance_ms: each run then searches it (about 8 runs a run).
bool needs_delay_tolerance(std::span<const FailureEvent> events);

/// The limit-state value of a run: the smallest of the events' margins (failure when ≤ 0).
double limit_state_value(std::span<const FailureEvent> events, const RunRecord& run);

}  // namespace rths
