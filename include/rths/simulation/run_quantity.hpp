// What a run yields that tables, thresholds, failure events and tuning constraints name: the
// criteria J1..J9 and the graded margins (run_record.hpp, docs/model.md §9).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "rths/simulation/run_record.hpp"

namespace rths {

struct RunQuantity {
  enum class Kind {
    kCriterion,      ///< J1..J9 (`criterion`): higher is worse
    kForceMargin,    ///< force_margin: lower is worse
    kCommandMargin,  ///< command_margin: lower is worse
    kStabilityMargin,  ///< stability_margin (1/s, docs/model.md §13): lower is worse
    kDelayMargin,      ///< delay_margin_ms (ms): lower is worse
    kDelayTolerance,   ///< delay_tolerance_ms (ms, by simulation; NaN unless computed): lower is worse
  };
  Kind kind = Kind::kCriterion;
  int criterion = 0;  ///< kCriterion: 0 = J1

  /// "J4", "force_margin", "command_margin", "stability_margin", "delay_margin_ms",
  /// "delay_tolerance_ms".
  std::string name() const;
  /// "%", "ms", "1".
  std::string unit() const;
  /// True for the criteria (a larger J is a worse test), false for the margins.
  bool higher_is_worse() const { return kind == Kind::kCriterion; }
  /// Its value in a run: NaN for a criterion of a run that did not finish.
  double of(const RunRecord& run) const;
  friend bool operator==(const RunQuantity&, const RunQuantity&) = default;
};

/// "J4" (any criterion, any case), "force_margin", "command_margin", "stability_margin",
/// "delay_margin_ms", "delay_tolerance_ms"; nullopt otherwise.
std::optional<RunQuantity> parse_run_quantity(std::string_view name);
/// "J1 ... J9, force_margin, command_margin, stability_margin, delay_margin_ms or
/// delay_tolerance_ms", for messages.
std::string run_quantity_names_text();

}  // namespace rths
