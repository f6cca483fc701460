// The [tune] table of a study file (docs/study-format.md, "Robust tuning"): its fields, read and
// checked by the tune room's parser (src/tune/tune_spec.cpp) when the study is read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rths/study/objective.hpp"
#include "rths/study/tune_constraint.hpp"

namespace rths {

/// One parameter `rths tune` searches ([tune.parameters.NAME]).
struct TuneParameter {
  std::string name;     ///< a number parameter of the tuned controller
  double lower = 0.0;   ///< bounds, in the parameter's unit; lower < upper, both within its range
  double upper = 0.0;
  bool log = false;     ///< search on a log scale (needs lower > 0)
  std::string where;    ///< "FILE:LINE" of its table
};

/// The [tune] table: what `rths tune` optimises (docs/study-format.md, "Robust tuning").
struct TuneSpec {
  std::string controller;            ///< label of the [controllers.*] entry tuned
  std::size_t controller_index = 0;  ///< its index in Study::controllers
  Objective objective;               ///< minimised over all of that entry's runs, pooled
  std::uint64_t budget = 0;          ///< evaluations of the objective, ≥ 1
  std::uint64_t seed = 1;            ///< the optimiser's own randomness
  std::uint64_t validation_samples = 128;  ///< fresh plants of the out-of-sample check, ≥ 1
  /// NLopt stages, from `algorithm = "GLOBAL+LOCAL"` (or one of them alone): global crs2,
  /// direct-l or isres; local bobyqa, cobyla or neldermead; empty = no such stage.
  std::string global_algorithm = "crs2";
  std::string local_algorithm = "bobyqa";
  double global_share = 0.6;         ///< share of the budget for the global stage, (0, 1)
  std::vector<TuneParameter> parameters;
  /// A set is feasible when every run is ok and it meets every constraint; infeasible sets rank
  /// by their violation (TuneEvaluation::violation).
  std::vector<TuneConstraint> constraints;
  /// The validation also estimates each entry's probability of failure by subset simulation
  /// (the study's [reliability] failure events and subset settings, else "not-ok" and defaults).
  bool validation_reliability = true;
  std::string where;                 ///< "FILE:LINE" of [tune]

  /// "crs2+bobyqa", "direct-l", "bobyqa": the stages, as `algorithm` spells them.
  std::string algorithm() const;
};

}  // namespace rths
