// A constraint of a robust tuning (`[tune] constraints`): a statistic of one run quantity over
// the tuning runs, bounded from above or below, e.g.
//
//     "min(force_margin) >= 0.2"    every run keeps 20 % of the actuator's force in reserve
//     "max(J4) <= 40"               no run's floor-1 error above 40 %
//     "p95(J2) <= 5"
//
// Statistics: those a tuning objective takes (stats/statistic.hpp: mean, std, min, pNN, max,
// cvarNN; cvarNN, the mean of the highest values, only of criteria). The rule of every table
// holds here too: a criterion's statistic is over the runs that finished ok; a margin's is over
// every run, since a run that stopped (force limit, divergence) has a margin ≤ −1 that says how
// early it stopped (docs/model.md §9), which is what a margin constraint is for.
//
// A parameter set violating a constraint is infeasible. By how much: violation() is the distance
// to the bound in units of the bound (|bound|, or 1 for a bound of 0), so that constraints of
// different quantities add up and the optimiser is pushed back towards the feasible region.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rths/simulation/run_quantity.hpp"
#include "rths/simulation/run_record.hpp"
#include "rths/stats/statistic.hpp"

namespace rths {

struct TuneConstraint {
  Statistic statistic;          ///< of those with StatisticInfo::in_objectives
  RunQuantity quantity;
  bool at_least = true;         ///< true: statistic ≥ bound; false: statistic ≤ bound
  double bound = 0.0;           ///< finite, in the quantity's unit

  /// As it reads back: "min(force_margin) >= 0.2".
  std::string text() const;
  /// The statistic over `runs` (criteria: the ok runs; margins: every run); NaN when no value.
  double value(std::span<const RunRecord> runs) const;
  /// 0 when `value` meets the bound, else |value − bound| / scale (scale = |bound|, or 1 when the
  /// bound is 0); a NaN value (no ok run to take a criterion's statistic over) is kUnmeasured.
  double violation(double value) const;
  /// The violation of a constraint whose statistic could not be taken: worse than any measured one.
  static constexpr double kUnmeasured = 1e6;
};

/// Parses one constraint; nullopt with `why` (what was expected) otherwise.
std::optional<TuneConstraint> parse_tune_constraint(std::string_view text, std::string* why);

}  // namespace rths
