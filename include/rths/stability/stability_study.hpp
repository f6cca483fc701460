// `rths stability STUDY.toml`: the linear stability analysis alone (docs/model.md §13), no
// simulation, for many plants drawn from the study's distributions, per controller entry × case,
// into a stability file (HDF5, docs/results-format.md "Stability file").
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rths/io/table.hpp"
#include "rths/study/study.hpp"

namespace rths {

struct StabilityStudyOptions {
  /// Plants per controller entry × case, drawn by Monte Carlo from the study's distributions
  /// (>= 1). Plant i is the study's Monte Carlo sample i (of the perturbed samples) for the same
  /// seed, whatever the study's own sampling method.
  std::uint64_t samples = 1000000;
  /// The plants' seed; the study's seed when not given.
  std::optional<std::uint64_t> seed;
  /// Worker threads; 0 = what the process may use.
  int threads = 0;
  /// Also delay_margin_ms (about 4x the cost for PI-P, 5x for SMC).
  bool delay_margin = true;
  /// How many of the least stable plants (smallest stability_margin) each group lists (0..1000).
  std::size_t least_stable = 10;
  /// Called now and then from a worker: plants analysed so far of all, seconds since the start.
  std::function<void(std::uint64_t done, std::uint64_t total, double seconds)> progress;

  bool IsValid(std::string* why) const;
};

/// What `rths stability` computed.
struct StabilityFile {
  std::string study_name, study_hash, study_text;
  std::string rths_version, git_commit, created_utc;
  std::int64_t numerics_version = 0;
  std::uint64_t seed = 0;
  std::uint64_t samples = 0;
  /// The study's sample number of plant 0 when the plants are the study's own samples (its
  /// method is Monte Carlo and the seed is its own): 1 with a nominal sample, else 0; plant i is
  /// then the study's sample i + first_study_sample. −1 otherwise (and in files before it).
  std::int64_t first_study_sample = -1;
  bool delay_margin = true;
  double seconds = 0.0;
  std::vector<std::string> parameter_names;  ///< the varying parameters, in order
  std::vector<std::string> parameter_units;
  std::vector<double> parameter_values;      ///< samples × parameter_names, row-major

  /// One controller entry × case: each plant's margins and modes.
  struct Group {
    std::string controller;
    std::string case_name;
    std::vector<double> stability_margin_per_s;      ///< 1/s; NaN where the analysis failed
    std::vector<double> delay_margin_ms;             ///< ms; +inf none; NaN not computed or failed
    std::vector<double> least_damped_frequency_Hz;   ///< Hz
    std::vector<double> least_damped_damping_ratio;  ///< 1
    std::vector<std::uint64_t> least_stable;         ///< plant indices, smallest stability_margin first
    std::uint64_t failed = 0;                        ///< plants whose analysis failed (the first message below)
    std::string first_failure;
    std::vector<std::string> non_smooth_states;      ///< at some plant (finite differences only), sorted
    std::vector<std::uint8_t> margin_basis;          ///< per plant (margin_basis flags; kUnknown failed)
  };
  std::vector<Group> groups;  ///< controller-major, then case, in the study's order

  void write(const std::filesystem::path& path) const;
  static StabilityFile read(const std::filesystem::path& path);
  static bool is_stability_file(const std::filesystem::path& path);
};

/// The analysis of `study`'s controllers and cases over opts.samples plants. Throws InputError for
/// invalid options, and what the study's controllers or cases throw when they are built.
StabilityFile run_stability_study(const Study& study, const StabilityStudyOptions& options);

/// The default output: the study's output with ".stability.h5" for ".h5".
std::filesystem::path default_stability_output(const Study& study);

/// `rths summary STAB.h5`: the stability table (stats/stability_table.hpp), then the least stable
/// plants of each group with their parameters.
std::vector<Table> stability_file_tables(const StabilityFile& f);

}  // namespace rths
