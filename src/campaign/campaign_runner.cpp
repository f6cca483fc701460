#include "rths/campaign/campaign_runner.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/core.h>
#include <future>
#include <mutex>
#include <optional>
#include <thread>

#include "rths/error.hpp"
#include "rths/io/progress_display.hpp"
#include "rths/io/results_file.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/version.hpp"
#include "rths/campaign/history_replay.hpp"
#include "simulation/noise_cache.hpp"
#include "util/utc_time.hpp"
#include "util/interruption.hpp"
#include "util/test_hooks.hpp"
#include "util/available_cpus.hpp"

namespace rths {
namespace {

using Clock = std::chrono::steady_clock;


/// Removes "<output>.tmp-<pid>" files left by a process killed while writing the results file,
/// when that process is gone.
void remove_stale_temporaries(const std::filesystem::path& output) {
  std::error_code ec;
  const auto dir = output.parent_path().empty() ? std::filesystem::path(".") : output.parent_path();
  const std::string prefix = output.filename().string() + ".tmp-";
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const bool alive = std::filesystem::exists("/proc/" + pid, ec);
    if (!alive) std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace

ResultsFile results_skeleton(const Campaign& campaign) {
  const Study& s = campaign.study();
  ResultsFile f;
  f.study_name = s.name;
  f.study_hash = s.hash();
  f.study_text = s.text;
  f.method = std::string(to_string(s.method));
  f.seed = s.seed;
  f.rths_version = kVersion;
  f.git_commit = kGitCommit;
  f.warnings = s.warnings;
  for (const auto& p : s.parameters) {
    f.parameter_names.push_back(p.name);
    f.parameter_units.push_back(p.unit);
    f.parameter_symbols.push_back(find_plant_parameter(p.name)->latex);
    f.parameter_distributions.push_back(p.distribution.describe());
  }
  for (const auto& c : s.controllers) {
    f.controllers.push_back(c.label);
    f.controller_types.push_back(c.spec.type);
  }
  for (const auto& c : s.cases) f.cases.push_back(c.label);
  for (const auto& m : s.motions) {
    f.motions.push_back(m.label);
    f.motion_intensities.push_back(m.intensity);
  }
  f.num_samples = campaign.num_samples();
  if (s.method == SamplingMethod::kSaltelli) {
    f.saltelli_base = s.saltelli_base;
    f.design_parameters = s.varying_parameters();
  }
  for (std::uint64_t i = 0; i < f.num_samples; ++i) {
    const auto v = campaign.parameter_values(i);
    f.sample_values.insert(f.sample_values.end(), v.begin(), v.end());
    f.nominal.push_back(campaign.is_nominal(i) ? 1 : 0);
  }
  f.allocate_runs();
  return f;
}

bool CampaignRunOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (threads < 0) return fail("threads must be >= 0");
  if (batch_runs == 0) return fail("batch_runs must be >= 1");
  if (!(batch_seconds > 0.0)) return fail("batch_seconds must be > 0");
  if (shard_count == 0 || shard_index >= shard_count) {
    return fail("shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                ": expected 0 <= K < N");
  }
  return true;
}

std::filesystem::path journal_path(const std::filesystem::path& output) {
  auto p = output;
  p += ".journal";
  return p;
}

std::filesystem::path shard_path(const std::filesystem::path& output, std::uint32_t index, std::uint32_t count) {
  auto p = output;
  p.replace_extension();
  p += fmt::format(".shard-{}-of-{}", index, count);
  p += output.extension();
  return p;
}

namespace {

/// The scenario (case and motion) of a run, as Campaign::scenario_index numbers them.
std::size_t scenario_of_run(const Campaign& campaign, std::uint64_t index) {
  return campaign.scenario_index(campaign.run_key(index));
}

/// Refuses to touch another study's results (or another shard's) without --overwrite; returns
/// the previous results of this study at the output, if any, to resume from.
std::optional<ResultsFile> previous_results(const Study& study, const std::filesystem::path& output,
                                            const CampaignRunOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return std::nullopt;
  const auto [hash, name] = ResultsFile::read_identity(output);
  if (hash != study.hash()) {
    if (options.overwrite) return std::nullopt;
    throw InputError("'" + output.string() + "' holds results of study '" + name + "' (hash " + hash +
                     "), not of this study file (hash " + study.hash() + "); use --overwrite to replace it");
  }
  const auto [shard_index, shard_count] = ResultsFile::read_shard(output);
  if (options.overwrite) return std::nullopt;
  if (shard_index != options.shard_index || shard_count != options.shard_count) {
    throw InputError(fmt::format("'{}' holds shard {} of {} of this study, not shard {} of {}; use --overwrite to "
                                 "replace it",
                                 output.string(), shard_index, shard_count, options.shard_index, options.shard_count));
  }
  ResultsFile previous = ResultsFile::read(output);
  require_numerics_version(previous.numerics_version, previous.rths_version, "'" + output.string() + "'",
                           "its runs cannot be resumed or completed with other runs; use --overwrite to run the "
                           "study again, or finish it with the rths that started it");
  if (previous.format_version < 2 && shard_count > 1) {
    throw InputError("'" + output.string() + "' is a shard written by an older rths, whose shards hold other runs; "
                     "use --overwrite to run this shard again");
  }
  return previous;
}

/// What a run of the campaign starts from: the results so far and the runs still to do.
struct ResumeState {
  ResultsFile results;
  std::vector<char> done;  ///< per run index
  std::vector<std::uint64_t> pending;
};

/// The study's results so far: from a previous results file and the journal (records of runs
/// outside this shard are ignored).
ResumeState resume_state(const Campaign& campaign, const CampaignRunOptions& options,
                      const std::optional<ResultsFile>& previous, const std::vector<JournalRecord>& journaled,
                      CampaignRunSummary& summary) {
  const RunIndex& runs = campaign.runs();
  ResumeState p{results_skeleton(campaign), std::vector<char>(runs.num_runs(), 0), {}};
  auto mark = [&](std::uint64_t index, const RunRecord& r) {
    if (index >= runs.num_runs() || p.done[index] ||
        !RunIndex::in_shard(index, options.shard_index, options.shard_count)) {
      return;
    }
    p.done[index] = 1;
    p.results.store(runs.combination_of(index), runs.sample_of(index), r);
    ++summary.runs_already_done;
  };
  if (previous) {
    p.results.started_at = previous->started_at;
    for (std::size_t c = 0; c < previous->combinations.size(); ++c) {
      for (std::uint64_t i = 0; i < previous->num_samples; ++i) {
        if (previous->has_run(c, i)) mark(runs.index(c, i), previous->record(c, i));
      }
    }
  }
  for (const auto& r : journaled) mark(r.run_index, r.run);
  for (std::uint64_t i = 0; i < runs.num_runs(); ++i) {
    if (!p.done[i] && RunIndex::in_shard(i, options.shard_index, options.shard_count)) p.pending.push_back(i);
  }
  return p;
}

/// "run 12 (sample 3, PI-P, case 1, el-centro)", for messages.
std::string describe_run(const Campaign& campaign, std::uint64_t index) {
  const RunKey k = campaign.run_key(index);
  const Study& s = campaign.study();
  return fmt::format("run {} (sample {}, {}, case {}, {})", index, k.sample, s.controllers[k.controller].label,
                     s.cases[k.case_index].label, s.motions[k.motion].label);
}

/// What the worker threads share with the committing thread.
struct WorkerChannel {
  static constexpr std::uint64_t kEndMarker = std::numeric_limits<std::uint64_t>::max();
  tbb::concurrent_bounded_queue<JournalRecord> queue;  ///< finished runs, then an end marker
  std::atomic<bool> cancel{false};                     ///< set to stop starting runs
  std::atomic<std::uint64_t> started{0};               ///< runs started (for the fault hook)
  std::mutex mutex;
  std::string failure;  ///< the first worker failure, if any

  void fail(const std::string& why) {
    std::lock_guard lock(mutex);
    if (failure.empty()) failure = why;
    cancel = true;
  }
};

/// The pending runs cut into batches for the kernel: runs of one (controller, case, motion), in
/// index order (consecutive samples), at most kBatchLanes each when the controller has a batched
/// form, else one run each. Which runs share a batch never changes their results. The batches
/// are then grouped: the batches of one scenario (case, motion) that start at the same sample,
/// one per controller, run one after the other on one thread, so that the later controllers'
/// loops read the sensor noise the first one's generated (loop::NoiseCache: the noise of a
/// sample, case and motion is every controller's). The groups are ordered by scenario, so that
/// the workers need only a few scenarios at a time (each is released when its last run is
/// done: a full study held all 16 of its 9–15 MB scenarios at once).
std::vector<std::vector<std::span<const std::uint64_t>>> batch_groups_of(const Campaign& campaign,
                                                                           const std::vector<std::uint64_t>& pending) {
  using Batch = std::span<const std::uint64_t>;
  std::vector<Batch> batches;
  const RunIndex& runs = campaign.runs();
  std::size_t start = 0;
  while (start < pending.size()) {
    const std::size_t combination = runs.combination_of(pending[start]);
    const bool batched = campaign.batched(runs.combination_key(combination).controller);
    const std::size_t limit = batched ? kBatchLanes : 1;
    std::size_t end = start + 1;
    while (end < pending.size() && end - start < limit && runs.combination_of(pending[end]) == combination) ++end;
    batches.emplace_back(pending.data() + start, end - start);
    start = end;
  }
  // Stable: within a group, the controllers in the study's order.
  auto place = [&](Batch b) { return std::make_pair(scenario_of_run(campaign, b.front()), runs.sample_of(b.front())); };
  std::stable_sort(batches.begin(), batches.end(), [&](Batch a, Batch b) { return place(a) < place(b); });
  std::vector<std::vector<Batch>> groups;
  for (std::size_t i = 0; i < batches.size(); ++i) {
    if (i == 0 || place(batches[i]) != place(batches[i - 1])) groups.emplace_back();
    groups.back().push_back(batches[i]);
  }
  return groups;
}

/// Starts a thread that simulates `pending` in batches on a TBB arena of `threads` workers and
/// pushes each run's record into the channel, then the end marker (always, even after a failure).
std::thread start_workers(const Campaign& campaign, const std::vector<std::uint64_t>& pending, int threads,
                          WorkerChannel& channel) {
  return std::thread([&campaign, &pending, threads, &channel] {
    try {
      const auto groups = batch_groups_of(campaign, pending);
      // Pending runs per scenario: the worker that finishes a scenario's last one releases it.
      std::vector<std::atomic<std::uint64_t>> remaining(campaign.num_scenarios());
      for (const std::uint64_t index : pending) remaining[scenario_of_run(campaign, index)].fetch_add(1);
      // The sensor noise a group's first controller generates, for the others (noise_cache.hpp);
      // freed when the runs are done.
      loop::NoiseCachePool noise_caches;
      tbb::task_arena arena(std::max(1, threads));
      arena.execute([&] {
        tbb::parallel_for_each(groups.begin(), groups.end(), [&](const std::vector<std::span<const std::uint64_t>>& group) {
          const loop::NoiseCacheLease noise_cache(noise_caches);
          for (const std::span<const std::uint64_t> batch : group) {
            // Whatever happens to the batch (done, thrown, or skipped after a cancel), its runs no longer
            // need the scenario: the worker that settles a scenario's last pending run releases it.
            struct ScenarioRelease {
              const Campaign& campaign;
              std::atomic<std::uint64_t>& remaining;
              std::uint64_t runs, first_run;
              ~ScenarioRelease() {
                if (remaining.fetch_sub(runs) == runs) {
                  const RunKey k = campaign.run_key(first_run);
                  campaign.release_scenario(k.case_index, k.motion);
                }
              }
            } release{campaign, remaining[scenario_of_run(campaign, batch.front())], batch.size(), batch.front()};
            if (channel.cancel.load(std::memory_order_relaxed)) continue;
            try {
              std::vector<RunKey> keys;
              for (const std::uint64_t index : batch) {
                if (test_hooks::active()) test_hooks::fault_point("worker-run-" + std::to_string(++channel.started));
                keys.push_back(campaign.run_key(index));
              }
              auto results = campaign.run_batch(keys);
              for (std::size_t i = 0; i < batch.size(); ++i) {
                channel.queue.push(JournalRecord{batch[i], std::move(results[i])});
              }
            } catch (const std::exception& e) {
              channel.fail("a worker failed on " + describe_run(campaign, batch.front()) +
                           (batch.size() > 1 ? fmt::format(" (a batch of {} runs)", batch.size()) : "") + ": " + e.what());
            }
          }
        });
      });
    } catch (const std::exception& e) {  // the scheduler itself (e.g. out of memory)
      channel.fail(std::string("the worker threads failed: ") + e.what());
    }
    channel.queue.push(JournalRecord{WorkerChannel::kEndMarker, {}});
  });
}

/// Simulates the pending runs on the workers while this thread alone commits their records to
/// the journal in batches and reports progress. A failure anywhere (a worker, the journal, the
/// progress display) stops the workers; what was committed stays in the journal, and the failure
/// is rethrown as std::runtime_error saying where it happened.
void simulate_pending(const Campaign& campaign, const CampaignRunOptions& options, ResumeState& state,
                      RunJournal& journal, CampaignRunSummary& summary, bool& stopped_early) {
  bool interrupted = false;
  ProgressDisplay progress(options.progress, options.log_interval_s, summary.runs_total, summary.runs_already_done, "runs");
  WorkerChannel channel;
  channel.queue.set_capacity(4096);
  const int threads = threads_or_available(options.threads);
  std::thread workers = start_workers(campaign, state.pending, threads, channel);

  std::vector<JournalRecord> batch;
  auto last_commit = Clock::now();
  std::string main_failure;
  auto commit = [&] {
    if (batch.empty()) return;
    if (test_hooks::active()) test_hooks::fault_point("commit");
    journal.append(batch);
    const RunIndex& runs = campaign.runs();
    for (const auto& r : batch) state.results.store(runs.combination_of(r.run_index), runs.sample_of(r.run_index), r.run);
    summary.runs_done_now += batch.size();
    batch.clear();
    last_commit = Clock::now();
  };
  while (true) {
    JournalRecord r;
    channel.queue.pop(r);
    if (r.run_index == WorkerChannel::kEndMarker) break;
    if (!main_failure.empty() || stopped_early) continue;  // drain, so that no worker blocks on a full queue
    if (!interrupted && interruption::requested()) {  // Ctrl-C, or a scheduler's SIGTERM
      interrupted = true;
      channel.cancel = true;  // batches in flight finish; their results are committed below
    }
    try {
      batch.push_back(std::move(r));
      if (batch.size() >= options.batch_runs ||
          std::chrono::duration<double>(Clock::now() - last_commit).count() >= options.batch_seconds) {
        commit();
      }
      if (options.stop_after_runs && summary.runs_done_now >= options.stop_after_runs) {
        stopped_early = true;
        channel.cancel = true;
      }
      if (test_hooks::active()) test_hooks::fault_point("progress");
      progress.update(summary.runs_done_now + batch.size());
    } catch (const std::exception& e) {
      main_failure = e.what();
      channel.cancel = true;
    }
  }
  workers.join();
  // The records of runs that finished before a worker failed are valid: keep them.
  if (main_failure.empty() && !stopped_early) {
    try {
      commit();
      progress.finish(summary.runs_done_now);
    } catch (const std::exception& e) {
      main_failure = e.what();
    }
  }
  // A signal after the last result still stops before the results file is written.
  if (main_failure.empty() && !stopped_early && (interrupted || interruption::requested())) {
    summary.interrupted_by_signal = interruption::signal_number();
    stopped_early = true;
  }
  const std::string failure = !main_failure.empty() ? main_failure : channel.failure;
  if (!failure.empty()) {
    throw std::runtime_error(fmt::format("{}; the {} runs committed so far are kept in '{}': fix the cause and re-run "
                                         "the same command to resume",
                                         failure, summary.runs_already_done + summary.runs_done_now,
                                         journal.path().string()));
  }
}

}  // namespace

CampaignRunSummary run_campaign(const Campaign& campaign, const CampaignRunOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("run option " + why);
  const Study& study = campaign.study();
  CampaignRunSummary summary;
  summary.output = options.output.empty() ? study.output : options.output;
  const bool sharded = options.shard_count > 1;
  if (sharded && options.output.empty()) summary.output = shard_path(study.output, options.shard_index, options.shard_count);
  summary.runs_total = campaign.runs().runs_in_shard(options.shard_index, options.shard_count);
  const auto journal_file = journal_path(summary.output);
  const auto start = Clock::now();

  std::error_code ec;
  if (!summary.output.parent_path().empty()) std::filesystem::create_directories(summary.output.parent_path(), ec);
  // One process at a time per results file, from here to the end (the journal's lock, released
  // however it ends), taken before anything of an earlier run is read.
  const bool journal_existed = std::filesystem::exists(journal_file, ec);
  std::vector<JournalRecord> journaled;
  RunJournal journal(journal_file, study.hash(), campaign.num_runs(), journaled,
                     study.path.empty() ? std::string() : std::filesystem::absolute(study.path).string(), study.text,
                     options.overwrite);
  std::optional<ResultsFile> previous;
  try {
    previous = previous_results(study, summary.output, options);
  } catch (...) {  // refused (another study's results): the journal this made goes too
    if (!journal_existed) journal.remove();
    throw;
  }
  remove_stale_temporaries(summary.output);
  ResumeState state = resume_state(campaign, options, previous, journaled, summary);
  state.results.shard_index = options.shard_index;
  state.results.shard_count = options.shard_count;
  if (!previous) state.results.started_at = utc_now();
  journaled.clear();

  auto count_not_ok = [&](const ResultsFile& f) {
    for (const auto& c : f.combinations) {
      for (auto s : c.status) summary.runs_not_ok += s > 0;
    }
  };
  if (state.pending.empty() && previous && previous->complete) {  // nothing to do: leave the file as it is
    summary.complete = true;
    summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    count_not_ok(*previous);
    journal.remove();
    return summary;
  }

  bool stopped_early = false;
  simulate_pending(campaign, options, state, journal, summary, stopped_early);
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  count_not_ok(state.results);
  if (stopped_early) return summary;

  ResultsFile& results = state.results;
  results.complete = results.runs_done() == summary.runs_total;
  summary.complete = results.complete;
  results.finished_at = results.complete ? utc_now() : "";
  // Shards keep no histories: the merge replays them over the whole study.
  const auto writing = Clock::now();
  results.write(summary.output, sharded ? ResultsFile::HistorySource{} : history_source(campaign, results));
  summary.write_seconds = std::chrono::duration<double>(Clock::now() - writing).count();
  journal.remove();
  return summary;
}

}  // namespace rths
