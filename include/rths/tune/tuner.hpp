// Room tune/ (tuner.hpp, tune_summary.hpp, tune_file.hpp, tune_journal.hpp): robust tuning of
// a controller entry over a study's plants, on top of campaign/ and study/, and the tuning file
// and journal it writes.
//
// Robust tuning (`rths tune`, the study's [tune] table): NLopt searches a controller's parameters
// for the lowest objective over all of the study's runs of that controller (every sample, case
// and motion), with common random numbers: every evaluation meets the same plants and the same
// sensor noise, so that two evaluations differ by their parameters alone. A parameter set is
// feasible only if every run finishes ok and it meets every [tune] constraint (e.g.
// "min(force_margin) >= 0.2"); infeasible sets rank below every feasible one, among themselves
// by how far they are from feasible. After the budget, the original and the tuned parameters
// (and the study's other controllers) are checked on fresh plants that took no part in the
// search: the objective, the constraints, the share of plants not ok with its exact bound, and
// the probability of failure by subset simulation.
//
// Deterministic: the optimiser is seeded by [tune] seed, the runs are bitwise independent of
// threads and batches, so the same study gives the same evaluations in the same order, for any
// thread count, and a killed tuning resumes from its journal to the same result.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/io/progress_display.hpp"
#include "rths/tune/tune_file.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/study/study.hpp"

namespace rths {

struct TuneOptions {
  int threads = 0;                       ///< worker threads; 0 = all cores
  std::filesystem::path output;          ///< tuning file; empty = default_tune_output(study)
  bool overwrite = false;                ///< discard another study's tuning at `output`
  ProgressMode progress = ProgressMode::kAuto;
  double log_interval_s = 10.0;          ///< seconds between plain log lines

  bool IsValid(std::string* why) const;
};

/// "<study output without .h5>.tune.h5", e.g. results/tune-pi-p.tune.h5.
std::filesystem::path default_tune_output(const Study& study);

/// Runs the tuning of `study.tune` (InputError when the study has none), writes the tuning
/// file and returns its contents. Resumes from "<output>.journal" when one is there; returns the
/// file as it is when `output` already holds this study's finished tuning.
TuneFile run_tune(const Study& study, const TuneOptions& options);

/// One evaluation of the campaign's study's [tune] objective at parameter values `values` (in
/// the order of [tune.parameters]): every run of the tuned entry, in parallel on the calling
/// TBB context. What `rths tune` records for that point (index and stage left 0).
TuneEvaluation evaluate_parameters(const Campaign& campaign, const std::vector<double>& values);

/// The seed of the validation plants and noise: derived from the study's seed alone.
std::uint64_t validation_seed(const Study& study);

/// What the validation's subset simulation estimates and how: the study's [reliability] table
/// (its failure events, N per level, p0, most levels and seed) or, without one, failure =
/// "not-ok" with the table's defaults and the validation seed.
ReliabilitySpec validation_reliability_spec(const Study& study);

/// The tuned entry's specification: the study entry's, with the tuned parameters set to `values`.
ControllerSpec tuned_spec(const Study& study, const std::vector<double>& values);

/// The tuned entry's label: "<LABEL>-tuned".
std::string tuned_label(const std::string& label);

}  // namespace rths
