// `rths reliability`: for every controller entry × case × motion of a study, the probability of
// failure over the study's parameter distributions by the [reliability] table's method, into a
// reliability file (reliability_file.hpp). Deterministic (the same study and seed give the same
// file for any thread count) and resumable: every evaluation of the limit state is journalled
// ("<REL.h5>.journal") before the estimator goes on, and the same command after a kill replays
// the journalled values — the estimators are deterministic, so they ask for the same points in
// the same order — and simulates only what is missing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "rths/reliability/reliability_file.hpp"
#include "rths/reliability/subset_simulation.hpp"
#include "rths/study/study.hpp"

namespace rths {

struct ReliabilityProgress {
  std::size_t combination = 0, combinations = 0;  ///< which estimate, of how many
  std::string label;                              ///< "PI-P, case 1, el-centro"
  std::uint64_t runs = 0;                         ///< evaluations of this estimate so far
  std::uint64_t replayed = 0;                     ///< of those, taken from the journal
  double seconds = 0.0;                           ///< since the command started
};

struct ReliabilityOptions {
  std::filesystem::path output;  ///< empty: the study's output with ".reliability.h5"
  int threads = 0;               ///< 0: all cores; else ≥ 1
  bool overwrite = false;        ///< discard an existing journal or file of another study
  /// Called after every evaluation batch (from the calling thread).
  std::function<void(const ReliabilityProgress&)> progress;
  /// Called once when a journal holds evaluations of an interrupted run: how many.
  std::function<void(std::uint64_t evaluations)> resuming;
  bool IsValid(std::string* why) const;
};

/// From e.replicate_probability and e.replicate_cov: e.probability (their mean), e.cov (the
/// mean's: the larger of the one from their reported variances and replicate_spread/√k, which
/// counts the replicates that found no failure), e.beta, e.replicate_spread (their sample CoV,
/// every replicate) and e.warning
/// when one replicate found no failure where another did, or their spread is more than twice the
/// mean of the CoVs they report.
void combine_replicates(ReliabilityEstimate& e);

std::filesystem::path default_reliability_output(const Study& study);

/// Throws InputError without [reliability], for bad options, or when the output or its
/// journal belongs to another study (unless overwrite); InterruptedError-like std::runtime_error
/// "interrupted" when SIGINT/SIGTERM arrived (the journal kept).
ReliabilityFile run_reliability(const Study& study, const ReliabilityOptions& options);

/// Subset simulation's options from a [reliability] table (N per level, p0, most levels, seed);
/// InputError naming the table when they are not valid.
SubsetOptions subset_options(const ReliabilitySpec& spec);

}  // namespace rths
