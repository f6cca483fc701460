// Runs a campaign in parallel (oneTBB), commits results in batches to the run journal, shows
// progress, and finally writes the HDF5 results file. Re-running the same study resumes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "rths/io/progress_display.hpp"
#include "rths/io/results_file.hpp"
#include "rths/campaign/campaign.hpp"

namespace rths {

struct CampaignRunOptions {
  int threads = 0;                       ///< worker threads; 0 = all cores
  std::filesystem::path output;          ///< results file; empty = the study's `output`
  bool overwrite = false;                ///< discard results of another study at `output`
  std::uint64_t batch_runs = 64;         ///< commit after this many results ...
  double batch_seconds = 2.0;            ///< ... or this long since the last commit, s
  using Progress = ProgressMode;
  Progress progress = Progress::kAuto;   ///< kAuto: a bar on a terminal, log lines otherwise
  double log_interval_s = 10.0;          ///< seconds between plain log lines
  /// Test hook: stop (as if killed, without finishing) after this many committed results; 0 = never.
  std::uint64_t stop_after_runs = 0;
  /// Run only shard `shard_index` of `shard_count`: the runs whose index ≡ shard_index (mod
  /// shard_count). The output is then a shard file, to be combined by merge_shards.
  std::uint32_t shard_index = 0;
  std::uint32_t shard_count = 1;

  bool IsValid(std::string* why) const;
};

struct CampaignRunSummary {
  std::uint64_t runs_total = 0;
  std::uint64_t runs_already_done = 0;  ///< found in the journal or results file at start
  std::uint64_t runs_done_now = 0;
  std::uint64_t runs_not_ok = 0;        ///< over all runs: force limit, diverged or error
  double seconds = 0.0;        ///< from the start to the last run's commit, s
  double write_seconds = 0.0;  ///< then writing the results file, the kept histories' replays included, s
  bool complete = false;
  /// SIGINT or SIGTERM stopped the run (after the commit in progress); 0 otherwise.
  int interrupted_by_signal = 0;
  std::filesystem::path output;
};

/// Throws InputError when `output` holds another study's results and overwrite is off, or when
/// another process is running a study into `output` (RunLock). When the process has installed
/// the interruption handlers (util/interruption.hpp), SIGINT or SIGTERM stop the run after the
/// commit in progress: every received result is committed, no results file is written, and the
/// summary says which signal it was.
CampaignRunSummary run_campaign(const Campaign& campaign, const CampaignRunOptions& options);

/// The journal that goes with a results file: "<output>.journal".
std::filesystem::path journal_path(const std::filesystem::path& output);

/// "results/x.h5" → "results/x.shard-2-of-4.h5".
std::filesystem::path shard_path(const std::filesystem::path& output, std::uint32_t index, std::uint32_t count);

/// The empty results of a campaign (identity, index, samples; every run pending).
ResultsFile results_skeleton(const Campaign& campaign);

}  // namespace rths
