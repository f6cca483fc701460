// What `rths reliability` writes (REL.h5, docs/results-format.md "Reliability files"): per
// controller entry × case × motion, the estimate of the probability of failure — its method,
// P_f, CoV or interval, runs used, β and the design or worst point — as one row of flat datasets
// under /estimates (h5py, pandas and MATLAB read them as columns), and per row the subset levels
// (thresholds, conditional probabilities, acceptance rates, points and g) under /levels.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "rths/simulation/criteria.hpp"
#include "rths/simulation/numerics_version.hpp"

namespace rths {

struct ReliabilityEstimate {
  std::string controller, case_label, motion;
  std::string method;           ///< "monte-carlo", "subset", "form", "worst-case"
  double probability = 0.0;     ///< P_f (form: Φ(−β)); NaN for worst-case
  double cov = 0.0;             ///< subset, monte-carlo; NaN otherwise
  double ci95_low = 0.0, ci95_high = 0.0;  ///< monte-carlo (exact); NaN otherwise
  std::uint64_t runs = 0;
  std::uint32_t levels = 0;     ///< subset; 0 otherwise
  double beta = 0.0;            ///< form: ±‖u*‖; subset and monte-carlo: −Φ⁻¹(P_f); NaN without failures
  bool converged = true;
  std::string message;
  /// subset with replicates = K: each replicate's P_f and CoV (K = 1: the estimate's own), the
  /// sample CoV of the K estimates (NaN for K = 1), and a warning when they disagree beyond
  /// their CoVs or one found no failure where another did ("" otherwise). probability is their
  /// mean, cov Au & Beck's CoV of that mean, runs their sum; the levels are the first's.
  std::vector<double> replicate_probability, replicate_cov;
  double replicate_spread = std::numeric_limits<double>::quiet_NaN();
  std::string warning;
  /// form: the design point; worst-case: the worst point; otherwise empty. In standard normal
  /// coordinates and in the parameters' units, with the run there (status, margin, J1–J9).
  std::vector<double> point_u, point;
  std::string point_status;
  double point_g = 0.0;
  Criteria point_criteria;
  // subset only, per level:
  std::vector<double> level_threshold, level_probability, level_acceptance, level_gamma;
  std::vector<std::vector<double>> level_u, level_g;  ///< N × d and N values per level
};

struct ReliabilityFile {
  std::string study_name, study_hash, study_text;
  std::string method;
  std::vector<std::string> failure;           ///< the events, as written
  std::uint64_t seed = 0;
  std::vector<std::string> parameter_names;   ///< the varying parameters (the space's axes)
  std::vector<std::string> parameter_units;
  std::vector<std::string> parameter_distributions;
  std::string rths_version, git_commit, created_utc;
  /// The numerics version that computed its estimates (numerics_version.hpp); 1 when absent.
  std::int64_t numerics_version = kNumericsVersion;
  double seconds = 0.0;
  std::vector<ReliabilityEstimate> estimates;  ///< controller-major, then case, then motion

  /// Whole or not at all. Throws std::runtime_error naming the file.
  void write(const std::filesystem::path& path) const;
  /// Throws InputError naming the file when it is not a reliability file.
  static ReliabilityFile read(const std::filesystem::path& path);
  static bool is_reliability_file(const std::filesystem::path& path);
};

}  // namespace rths
