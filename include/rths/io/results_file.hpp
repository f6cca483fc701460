// The HDF5 results file of a study (schema: docs/results-format.md). Held in memory as
// ResultsFile; written whole to a temporary file and renamed into place, so the file at the
// path is always complete and readable.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "rths/simulation/numerics_version.hpp"
#include "rths/simulation/run_quantity.hpp"
#include "rths/simulation/run_record.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/io/run_index.hpp"

namespace rths {

/// Status codes stored per run: RunStatus as an integer, or kPendingStatus for a run not done.
inline constexpr std::int8_t kPendingStatus = -1;

struct ResultsFile {
  // Identity and provenance (root attributes, /study).
  std::string study_name;
  std::string study_hash;
  std::string study_text;
  std::string method;
  std::uint64_t seed = 0;
  std::string rths_version;
  /// The numerics version that computed the runs (numerics_version.hpp); 1 in files before it
  /// was recorded.
  std::int64_t numerics_version = kNumericsVersion;
  std::string git_commit;
  std::string started_at;   ///< ISO 8601 UTC
  std::string finished_at;  ///< ISO 8601 UTC; empty while incomplete
  bool complete = false;      ///< every run (of this shard) is done
  std::int64_t format_version = 3;  ///< as read (1: rths 0.1, other shard membership; 2: without margins)
  std::uint32_t shard_index = 0;  ///< a shard file holds the runs ≡ shard_index (mod shard_count)
  std::uint32_t shard_count = 1;  ///< 1 for a whole study
  /// What the study reader noticed but accepted (Study::warnings, e.g. a blocks controller with
  /// unstable poles); root attribute `warnings`, one per line (absent in older files).
  std::vector<std::string> warnings;

  // What was run (/index).
  std::vector<std::string> parameter_names;   ///< the study's parameters: a3, beta1, beta2, ke, then optional ones
  std::vector<std::string> parameter_units;
  /// LaTeX symbols of the parameters ("$a_3$"), for figures; empty in files of rths 0.2 and older.
  std::vector<std::string> parameter_symbols;
  std::vector<std::string> parameter_distributions;
  std::vector<std::string> controllers;       ///< labels, study order
  std::vector<std::string> controller_types;  ///< "pi-p", "smc", ...
  std::vector<std::string> cases;             ///< labels
  std::vector<std::string> motions;           ///< labels
  std::vector<double> motion_intensities;
  std::uint64_t saltelli_base = 0;               ///< saltelli design: base size N (0 otherwise)
  std::vector<std::string> design_parameters;    ///< saltelli design: its dimensions, in order

  // Samples (/samples).
  std::uint64_t num_samples = 0;
  std::vector<double> sample_values;    ///< num_samples × parameter_names.size(), row-major
  std::vector<std::int8_t> nominal;     ///< 1 for the nominal sample

  /// Per (controller, case, motion), per sample (/runs/<controller>/case<c>/<motion>/).
  struct Combination {
    std::vector<std::int8_t> status;          ///< RunStatus code or kPendingStatus
    std::vector<double> criteria;             ///< num_samples × kNumCriteria (J1 ms, J2–J9 %), NaN if none
    std::vector<double> stop_time_s;
    std::vector<double> peak_force_N;
    std::vector<std::int8_t> force_saturated;
    std::vector<double> force_margin;    ///< RunRecord::force_margin; NaN in files before version 3
    std::vector<double> peak_command_m;
    std::vector<double> command_margin;
    std::vector<double> stability_margin_per_s;  ///< RunRecord::stability_margin_per_s; NaN in files before version 4
    std::vector<double> delay_margin_ms;         ///< RunRecord::delay_margin_ms; NaN in files before version 4
    /// RunRecord::margin_basis as int8 (margin_basis::kUnknown is -1); -1 in files before version 5
    std::vector<std::int8_t> margin_basis;
    std::vector<double> delay_tolerance_ms;      ///< RunRecord::delay_tolerance_ms; NaN in files before version 5
    std::vector<std::int8_t> delay_tolerance_capped;  ///< RunRecord::delay_tolerance_capped as 0/1
    std::vector<std::string> message;
  };
  std::vector<Combination> combinations;  ///< index (controller · K + case) · M + motion

  /// A kept time history (/histories/<controller>/case<c>/<motion>/sample_<i>).
  struct KeptHistory {
    std::uint64_t sample = 0;
    std::size_t combination = 0;
    std::string reason;  ///< "nominal" or "worst J4 #1" etc.
    TimeHistory history;
    std::array<TickSeries, 3> reference_m;
  };
  std::vector<KeptHistory> histories;

  /// The numbering of this study's runs and combinations (run_index.hpp).
  RunIndex run_index() const { return RunIndex(num_samples, controllers.size(), cases.size(), motions.size()); }
  std::size_t num_combinations() const { return run_index().num_combinations(); }
  std::size_t combination_index(std::size_t controller, std::size_t case_index, std::size_t motion) const {
    return run_index().combination(controller, case_index, motion);
  }
  /// Sizes every per-combination array for num_samples, all runs pending.
  void allocate_runs();
  /// Stores one run's record.
  void store(std::size_t combination, std::uint64_t sample, const RunRecord& r);
  /// False while the run is pending.
  bool has_run(std::size_t combination, std::uint64_t sample) const;
  /// The stored record of a run that is not pending.
  RunRecord record(std::size_t combination, std::uint64_t sample) const;
  /// J1–J9 of one run (NaN where it has none).
  std::span<const double> criteria_of(std::size_t combination, std::uint64_t sample) const;
  /// Runs done, over all combinations.
  std::uint64_t runs_done() const;
  /// True when some run recorded delay_tolerance_ms (its study had [stability] delay_tolerance).
  bool has_delay_tolerance() const;
  /// Throws InputError, naming `what` and the file's study, when a quantity needs what the file
  /// does not hold (delay_tolerance_ms of a study without [stability] delay_tolerance = true).
  void require(const RunQuantity& quantity, const std::string& what) const;

  /// Produces the next history to store (returns false when there are no more). Histories are
  /// written one at a time, so only one needs to be in memory.
  using HistorySource = std::function<bool(KeptHistory&)>;

  /// Atomic write (temporary file + rename), with `histories` and then those of `more`.
  /// Throws std::runtime_error naming the path; the file at `path`, if any, is then untouched.
  void write(const std::filesystem::path& path, const HistorySource& more = {}) const;
  /// Reads and validates; corrupted data (checksums) or a foreign file give InputError.
  static ResultsFile read(const std::filesystem::path& path);
  /// Reads only the study hash and name (cheap), or throws InputError.
  static std::pair<std::string, std::string> read_identity(const std::filesystem::path& path);
  /// Reads only the numerics version and the rths version that wrote the file (cheap).
  static std::pair<std::int64_t, std::string> read_numerics(const std::filesystem::path& path);
  /// Reads only (shard_index, shard_count).
  static std::pair<std::uint32_t, std::uint32_t> read_shard(const std::filesystem::path& path);
};

/// The group name of a case: "case<label>" for a label of digits only ("1" → "case1", a case
/// file 10.json → "case10"), otherwise the label. analysis/rths_io.py applies the same rule.
std::string case_group_name(const std::string& label);

}  // namespace rths
