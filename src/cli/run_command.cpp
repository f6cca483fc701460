// `rths run STUDY.toml`: the campaign, in parallel, resumable.
#include <fmt/core.h>

#include "commands.hpp"
#include "rths/error.hpp"
#include "rths/study/campaign_runner.hpp"

namespace rths::cli {
namespace {

struct RunArgs {
  std::string study;
  int threads = 0;
  std::string output;
  bool overwrite = false;
  std::string progress = "auto";
  std::uint64_t stop_after = 0;
};

int run_run(const RunArgs& a) {
  Study study = Study::from_file(a.study);
  CampaignRunOptions o;
  o.threads = a.threads;
  o.output = a.output;
  o.overwrite = a.overwrite;
  o.stop_after_runs = a.stop_after;
  o.progress = a.progress == "bar"    ? CampaignRunOptions::Progress::kBar
               : a.progress == "log"  ? CampaignRunOptions::Progress::kLog
               : a.progress == "none" ? CampaignRunOptions::Progress::kNone
                                      : CampaignRunOptions::Progress::kAuto;
  fmt::print(stderr, "rths: study '{}' ({} samples x {} controllers x {} cases x {} motions); preparing...\n",
             study.name, study.num_samples(), study.controllers.size(), study.cases.size(), study.motions.size());
  const Campaign campaign(std::move(study));
  const auto s = run_campaign(campaign, o);
  fmt::print(stderr, "rths: {} runs: {} done before, {} now in {:.1f} s ({:.1f} runs/s); {} not ok{}\n",
             s.runs_total, s.runs_already_done, s.runs_done_now, s.seconds,
             s.seconds > 0 ? static_cast<double>(s.runs_done_now) / s.seconds : 0.0, s.runs_not_ok,
             s.complete ? "" : "; stopped early (re-run to resume)");
  fmt::print(stderr, "rths: results in {}\n", s.complete ? s.output.string() : journal_path(s.output).string());
  return s.complete ? 0 : 4;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "Run a robustness study (TOML, see docs/study-format.md) on all cores; write every run's J1-J9 to "
      "one HDF5 file. Re-running the same command resumes an interrupted study.\n"
      "Exit status: 0 complete, 2 bad input, 4 stopped early.");
  sub->add_option("study", args->study, "Study file (.toml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_option("--output", args->output, "Results file (default: the study's 'output' key)");
  sub->add_flag("--overwrite", args->overwrite, "Replace results of a different study at the output path");
  sub->add_option("--progress", args->progress, "Progress display: auto (bar on a terminal), bar, log, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  sub->add_option("--stop-after", args->stop_after,
                  "Stop after committing this many runs, as if interrupted (for testing resume)")
      ->group("");
  return [args] { return run_run(*args); };
}

}  // namespace rths::cli
