// What `rths tune` writes (TUNE.h5, docs/results-format.md "Tuning files"): every evaluation of
// the objective, the best parameter set and the out-of-sample validation. Readable with h5py,
// pandas (via h5py) and MATLAB's h5read.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "rths/simulation/numerics_version.hpp"
#include "rths/simulation/run_record.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {

/// One evaluation of the objective at one parameter set, on the tuning plants.
struct TuneEvaluation {
  std::uint32_t index = 0;          ///< 0, 1, ... in the order the optimiser asked
  std::uint8_t stage = 0;           ///< 0 global, 1 local
  std::vector<double> parameters;   ///< in the order of TuneFile::parameter_names, their units
  /// The objective over the runs that finished ok (all of them when feasible; for an infeasible
  /// set for information only: it ranks below every feasible one whatever its value). NaN when
  /// no run finished ok.
  double objective = CriteriaStatistics::kNaN;
  bool feasible = false;            ///< every run finished ok and every constraint is met
  std::uint64_t runs = 0;
  std::uint64_t runs_not_ok = 0;    ///< force limit, diverged or error
  /// Each [tune] constraint's statistic over the runs (TuneConstraint::value), in their order.
  std::vector<double> constraint_values;
  /// How far from feasible: the share of runs not ok plus every constraint's violation
  /// (TuneConstraint::violation); 0 exactly when feasible. Infeasible sets rank by it.
  double violation = 0.0;
  CriteriaStatistics statistics;    ///< over the runs that finished ok
};

/// Subset simulation of a validation entry's probability of failure over the study's plant
/// distributions, a plant failing when any of its runs (case × motion) meets a failure event.
struct ValidationReliability {
  bool estimated = false;           ///< false: not asked for ([tune] validation_reliability) or an older file
  double probability = CriteriaStatistics::kNaN;  ///< P_f; 0 when no level reached a failure
  double cov = CriteriaStatistics::kNaN;          ///< its coefficient of variation (NaN when P_f = 0)
  /// When P_f = 0: the estimated probability of the last level's event, which holds the
  /// failure region (P_f is below it, as far as subset simulation can tell); else NaN.
  double bound = CriteriaStatistics::kNaN;
  std::uint64_t plants = 0;         ///< plants simulated (each on every case and motion)
  std::uint32_t levels = 0;         ///< subset levels beyond level 0
  bool converged = false;           ///< a level reached the failure region
};

/// One controller on the validation plants.
struct TuneValidation {
  std::string label;                ///< the study's entry, or "<LABEL>-tuned"
  std::string role;                 ///< "original", "tuned" or "other"
  std::vector<double> parameters;   ///< original and tuned: the tuned parameters' values
  double objective = CriteriaStatistics::kNaN;  ///< over the runs that finished ok
  bool feasible = false;            ///< every run ok and every constraint met, as in the search
  std::uint64_t runs = 0, runs_not_ok = 0;
  std::vector<double> constraint_values;  ///< as TuneEvaluation's, on the validation runs
  double violation = 0.0;
  std::uint64_t plants = 0;         ///< validation plants
  std::uint64_t plants_not_ok = 0;  ///< plants on which any run was not ok
  /// One-sided 95 % exact (Clopper–Pearson) upper bound of the share of plants not ok.
  double plants_not_ok_upper95 = CriteriaStatistics::kNaN;
  ValidationReliability reliability;
  CriteriaStatistics statistics;    ///< over the runs that finished ok
  /// Every run, sample-minor within (case, motion): index (case · M + motion) · V + sample.
  /// Status, criteria and margins (the margins NaN in a version-1 file).
  std::vector<RunRecord> run_records;
};

struct TuneFile {
  std::int64_t format_version = 2;  ///< of the file read (1: before constraints and margins)
  // Identity and settings.
  std::string study_name, study_hash, study_text;
  std::string controller;           ///< the tuned entry's label
  std::string objective;            ///< as written in [tune]
  std::uint64_t budget = 0, seed = 0;
  std::string algorithm;            ///< "crs2+bobyqa" ...
  double global_share = 0.0;
  std::uint64_t samples = 0;        ///< tuning plants (the study's samples)
  std::vector<std::string> cases, motions;
  std::vector<std::string> constraints;  ///< as [tune] constraints reads back, in order
  std::uint64_t validation_samples = 0, validation_seed = 0;
  /// The validation's subset simulation: its failure events (empty when not run), N per level,
  /// p0, the most levels and the seed.
  std::vector<std::string> validation_failure;
  std::uint64_t validation_samples_per_level = 0;
  double validation_conditional_probability = 0.0;
  std::uint32_t validation_max_levels = 0;
  std::uint64_t validation_reliability_seed = 0;
  std::string rths_version, git_commit, created_utc;
  /// The numerics version that computed its evaluations (numerics_version.hpp); 1 when absent.
  std::int64_t numerics_version = kNumericsVersion;
  // Parameters searched.
  std::vector<std::string> parameter_names;
  std::vector<double> lower, upper, original;
  std::vector<bool> log_scale;
  // Results.
  std::vector<TuneEvaluation> evaluations;
  /// Index into evaluations of the best (lowest objective among the feasible; if none is
  /// feasible, the smallest violation, then the lowest objective).
  std::size_t best = 0;
  std::vector<TuneValidation> validation;
  double seconds = 0.0;             ///< wall time of the tuning (this process)

  std::uint64_t infeasible_count() const;
  const TuneEvaluation& best_evaluation() const { return evaluations.at(best); }

  /// Whole or not at all (temporary file, fsync, rename). Throws std::runtime_error.
  void write(const std::filesystem::path& path) const;
  /// Throws InputError naming the file when it cannot be read or is not a tuning file.
  static TuneFile read(const std::filesystem::path& path);
  /// True when the HDF5 file at `path` is a tuning file (not a results file).
  static bool is_tune_file(const std::filesystem::path& path);
};

/// True when a ranks above b by the rule of TuneFile::best (feasible first, then the smaller
/// violation, then the lower objective).
bool better_evaluation(const TuneEvaluation& a, const TuneEvaluation& b);

/// The position of the best evaluation by the rule of TuneFile::best (evaluations not empty).
std::size_t best_evaluation_index(const std::vector<TuneEvaluation>& evaluations);

}  // namespace rths
