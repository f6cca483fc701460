// `rths run STUDY.toml`: the campaign, in parallel, resumable.
#include <fmt/core.h>

#include <sys/resource.h>

#include "cli/mpi_ranks.hpp"
#include "commands.hpp"
#include "rths/error.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/simulation/criteria.hpp"
#include "util/interruption.hpp"
#include "util/available_cpus.hpp"


namespace rths::cli {
namespace {

struct RunArgs {
  std::string study;
  int threads = 0;
  std::string output;
  bool overwrite = false;
  std::string progress = "auto";
  std::uint64_t stop_after = 0;
  std::string shard;
  std::uint64_t batch_runs = 64;
};

/// Peak resident memory of this process, MB.
double peak_memory_MB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

/// "K/N" → (K, N) with 0 ≤ K < N.
std::pair<std::uint32_t, std::uint32_t> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t u1 = 0, u2 = 0;
      const auto k = std::stoul(s.substr(0, slash), &u1);
      const auto n = std::stoul(s.substr(slash + 1), &u2);
      if (u1 == slash && u2 == s.size() - slash - 1 && n >= 1 && k < n && n <= 1'000'000) {
        return {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(n)};
      }
    }
  } catch (const std::exception&) {
  }
  throw InputError("--shard '" + s + "': expected K/N with 0 <= K < N, e.g. 0/4");
}

void print_summary(const CampaignRunSummary& s, const std::string& who) {
  fmt::print(stderr, "rths{}: {} runs: {} done before, {} now in {:.1f} s ({:.1f} runs/s); {} not ok; peak memory {:.0f} MB{}\n",
             who, s.runs_total, s.runs_already_done, s.runs_done_now, s.seconds,
             s.seconds > 0 ? static_cast<double>(s.runs_done_now) / s.seconds : 0.0, s.runs_not_ok, peak_memory_MB(),
             s.complete ? "" : "; stopped early (re-run to resume)");
}

int run_run(const RunArgs& a) {
  Study study = Study::from_file(a.study);
  print_study_messages(study);
  CampaignRunOptions o;
  o.threads = a.threads;
  o.output = a.output;
  o.overwrite = a.overwrite;
  o.stop_after_runs = a.stop_after;
  o.batch_runs = a.batch_runs;
  o.progress = a.progress == "bar"    ? CampaignRunOptions::Progress::kBar
               : a.progress == "log"  ? CampaignRunOptions::Progress::kLog
               : a.progress == "none" ? CampaignRunOptions::Progress::kNone
                                      : CampaignRunOptions::Progress::kAuto;
  if (!a.shard.empty()) std::tie(o.shard_index, o.shard_count) = parse_shard(a.shard);
  if (launched_by_mpi()) {  // MPI is loaded only here (mpi_ranks.hpp)
    if (!a.shard.empty()) throw InputError("--shard cannot be combined with mpirun: each rank runs its own shard");
    MpiRunRequest request{std::move(study), o, &print_summary};
    return run_over_mpi_ranks(request);
  }
  const int threads = threads_or_available(o.threads);
  fmt::print(stderr, "rths: study '{}' ({} samples x {} controllers x {} cases x {} motions) on {} thread{}; preparing...\n",
             study.name, study.num_samples(), study.controllers.size(), study.cases.size(), study.motions.size(), threads,
             threads == 1 ? "" : "s");
  const Campaign campaign(std::move(study));
  interruption::install_handlers();  // Ctrl-C and SIGTERM end after the commit in progress
  const auto s = run_campaign(campaign, o);
  if (s.interrupted_by_signal != 0) {
    fmt::print(stderr, "\nrths: interrupted by {}: {} of {} runs are committed in '{}'; run the same command to resume\n",
               interruption::signal_name(s.interrupted_by_signal), s.runs_already_done + s.runs_done_now, s.runs_total,
               journal_path(s.output).string());
    return 128 + s.interrupted_by_signal;
  }
  print_summary(s, o.shard_count > 1 ? fmt::format(" (shard {}/{})", o.shard_index, o.shard_count) : "");
  fmt::print(stderr, "rths: results in {}\n", s.complete ? s.output.string() : journal_path(s.output).string());
  return s.complete ? 0 : 4;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "Run a robustness study (TOML, see docs/study-format.md) on all cores; write every run's " + criteria_span_text() +
          " to one HDF5 file. Re-running the same command resumes an interrupted study. Under mpirun, each rank "
      "runs a shard and rank 0 merges them.\n"
      "Ctrl-C (SIGINT) or SIGTERM stops after the commit in progress and says how many runs are committed. "
      "A second rths run of the same study and output is refused while the first runs.\n"
      "Exit status: 0 complete, 1 a failure while running (the message says where; the journal keeps every "
      "committed run: re-run to resume), 2 bad input (or the study is already running), 4 stopped early, "
      "130 interrupted by SIGINT, 143 by SIGTERM.");
  sub->add_option("study", args->study, "Study file (.toml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--threads", args->threads, "Worker threads (0 = all the CPUs this process may use: its affinity mask and cgroup quota)")->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_option("--output", args->output, "Results file (default: the study's 'output' key)");
  sub->add_flag("--overwrite", args->overwrite, "Replace results of a different study at the output path");
  sub->add_option("--progress", args->progress, "Progress display: auto (bar on a terminal), bar, log, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  sub->add_option("--shard", args->shard,
                  "K/N: run only shard K of N (runs whose index is K mod N) into its own file "
                  "(default <output>.shard-K-of-N.h5); combine the shards with rths merge");
  sub->add_option("--batch-runs", args->batch_runs, "Commit results to the journal after this many runs (or 2 s)")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sub->add_option("--stop-after", args->stop_after,
                  "Stop after committing this many runs, as if interrupted (for testing resume)")
      ->group("");
  return [args] { return run_run(*args); };
}

}  // namespace rths::cli
