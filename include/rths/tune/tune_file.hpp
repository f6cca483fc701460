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

#include "rths/simulation/run_record.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {

/// One evaluation of the objective at one parameter set, on the tuning plants.
struct TuneEvaluation {
  std::uint32_t index = 0;          ///< 0, 1, ... in the order the optimiser asked
  std::uint8_t stage = 0;           ///< 0 global, 1 local
  std::vector<double> parameters;   ///< in the order of TuneFile::parameter_names, their units
  /// The objective over all runs when feasible; when not, over the finished runs (for
  /// information: an infeasible set ranks below every feasible one whatever its value).
  double objective = CriteriaStatistics::kNaN;
  bool feasible = false;            ///< every run finished ok
  std::uint64_t runs = 0;
  std::uint64_t runs_not_ok = 0;    ///< force limit, diverged or error
  CriteriaStatistics statistics;
};

/// One controller on the validation plants.
struct TuneValidation {
  std::string label;                ///< the study's entry, or "<LABEL>-tuned"
  std::string role;                 ///< "original", "tuned" or "other"
  std::vector<double> parameters;   ///< original and tuned: the tuned parameters' values
  double objective = CriteriaStatistics::kNaN;
  bool feasible = false;
  std::uint64_t runs = 0, runs_not_ok = 0;
  std::uint64_t plants = 0;         ///< validation plants
  std::uint64_t plants_not_ok = 0;  ///< plants on which any run was not ok
  /// One-sided 95 % exact (Clopper–Pearson) upper bound of the share of plants not ok.
  double plants_not_ok_upper95 = CriteriaStatistics::kNaN;
  CriteriaStatistics statistics;
  /// Every run, sample-minor within (case, motion): index (case · M + motion) · V + sample.
  std::vector<RunRecord> run_records;
};

struct TuneFile {
  // Identity and settings.
  std::string study_name, study_hash, study_text;
  std::string controller;           ///< the tuned entry's label
  std::string objective;            ///< as written in [tune]
  std::uint64_t budget = 0, seed = 0;
  std::string algorithm;            ///< "crs2+bobyqa" ...
  double global_share = 0.0;
  std::uint64_t samples = 0;        ///< tuning plants (the study's samples)
  std::vector<std::string> cases, motions;
  std::uint64_t validation_samples = 0, validation_seed = 0;
  std::string rths_version, git_commit, created_utc;
  // Parameters searched.
  std::vector<std::string> parameter_names;
  std::vector<double> lower, upper, original;
  std::vector<bool> log_scale;
  // Results.
  std::vector<TuneEvaluation> evaluations;
  /// Index into evaluations of the best (lowest objective among the feasible; if none is
  /// feasible, fewest runs not ok, then lowest objective).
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

/// True when a ranks above b by the rule of TuneFile::best (feasible first, then fewer runs not
/// ok, then the lower objective).
bool better_evaluation(const TuneEvaluation& a, const TuneEvaluation& b);

/// The position of the best evaluation by the rule of TuneFile::best (evaluations not empty).
std::size_t best_evaluation_index(const std::vector<TuneEvaluation>& evaluations);

}  // namespace rths
