// `rths reliability STUDY.toml`: the probability of failure of every controller entry × case ×
// motion of a study (its [reliability] table), into a reliability file; resumable.
#include <fmt/core.h>

#include <chrono>
#include <unistd.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/error.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/reliability/reliability_tables.hpp"
#include "util/interruption.hpp"

namespace rths::cli {
namespace {

struct ReliabilityArgs {
  std::string study;
  std::string output;
  int threads = 0;
  bool overwrite = false;
  std::string progress = "auto";
  std::string format = "text";
};

/// One line per estimate and batch on a terminal (rewritten in place), or a line every few
/// seconds in a log: estimate i of n, its runs, the elapsed time and an ETA from the estimates
/// done so far.
class ProgressLine {
 public:
  explicit ProgressLine(const std::string& mode)
      : bar_(mode == "bar" || (mode == "auto" && isatty(STDERR_FILENO))), none_(mode == "none") {}
  void operator()(const ReliabilityProgress& p) {
    if (none_) return;
    if (p.combination != current_) {
      current_ = p.combination;
      if (p.combination > 0) seconds_per_estimate_ = p.seconds / static_cast<double>(p.combination);
    }
    if (!bar_ && p.seconds - last_ < 5.0) return;
    last_ = p.seconds;
    const double eta = seconds_per_estimate_ * static_cast<double>(p.combinations - p.combination);
    const std::string line =
        fmt::format("rths: [{}/{}] {}: {} runs{}, {:.0f} s{}", p.combination + 1, p.combinations, p.label, p.runs,
                    p.replayed ? fmt::format(" ({} from the journal)", p.replayed) : "", p.seconds,
                    seconds_per_estimate_ > 0.0 ? fmt::format(", ETA {:.0f} s", eta) : "");
    if (bar_) {
      fmt::print(stderr, "\r{:<100}", line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
  }
  ~ProgressLine() {
    if (bar_ && last_ >= 0.0) fmt::print(stderr, "\n");
  }

 private:
  bool bar_, none_;
  std::size_t current_ = static_cast<std::size_t>(-1);
  double seconds_per_estimate_ = 0.0, last_ = -1e9;
};

int run_reliability_command(const ReliabilityArgs& a) {
  const Study study = Study::from_file(a.study);
  print_study_messages(study);
  if (!study.reliability) {
    throw InputError("study file '" + a.study + "' has no [reliability] table (see docs/study-format.md, \"Reliability\")");
  }
  const auto& r = *study.reliability;
  std::string events;
  for (const auto& e : r.failure) events += (events.empty() ? "" : ", ") + e.text();
  fmt::print(stderr, "rths: reliability of study '{}' by {}: {} estimates ({} controllers x {} cases x {} motions), "
                     "failure = any of {}\n",
             study.name, ReliabilitySpec::method_name(r.method),
             study.controllers.size() * study.cases.size() * study.motions.size(), study.controllers.size(),
             study.cases.size(), study.motions.size(), events);
  interruption::install_handlers();
  ReliabilityOptions o;
  o.output = a.output;
  o.threads = a.threads;
  o.overwrite = a.overwrite;
  ProgressLine line(a.progress);
  o.progress = [&line](const ReliabilityProgress& p) { line(p); };
  o.resuming = [](std::uint64_t n) { fmt::print(stderr, "rths: resuming: {} evaluations in the journal\n", n); };
  ReliabilityFile result;
  try {
    result = run_reliability(study, o);
  } catch (const std::runtime_error& e) {
    if (!interruption::requested()) throw;
    fmt::print(stderr, "\nrths: interrupted by {}; the journal keeps every evaluation: run the same command to resume\n",
               interruption::signal_name(interruption::signal_number()));
    return 128 + interruption::signal_number();
  }
  const auto format = format_of(a.format);
  fmt::print("{}", render(reliability_tables(result), format));
  for (const auto& e : result.estimates) {
    if (!e.warning.empty()) fmt::print(stderr, "rths: warning: {}, case {}, {}: {}\n", e.controller, e.case_label, e.motion, e.warning);
  }
  const std::filesystem::path output = a.output.empty() ? default_reliability_output(study) : std::filesystem::path(a.output);
  fmt::print(stderr, "rths: reliability in {} ({:.1f} s)\n", output.string(), result.seconds);
  return 0;
}

}  // namespace

Command add_reliability_command(CLI::App& app) {
  auto args = std::make_shared<ReliabilityArgs>();
  CLI::App* sub = app.add_subcommand(
      "reliability",
      "Probability of failure of every controller entry x case x motion over the study's plant distributions (its "
      "[reliability] table, docs/study-format.md): subset simulation, Monte Carlo, the design point (FORM) or the "
      "worst case in a box. Re-running the same command resumes an interrupted estimate; a second rths reliability of the same study and output is refused while the first runs.\n"
      "Exit status: 0 done, 1 a failure while running (re-run to resume), 2 bad input, 128+N interrupted by signal N.");
  sub->add_option("study", args->study, "Study file with a [reliability] table (.toml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--output", args->output, "Reliability file (default: the study's output with .reliability.h5)");
  sub->add_option("--threads", args->threads, "Worker threads (0 = all the CPUs this process may use: its affinity mask and cgroup quota)")->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_flag("--overwrite", args->overwrite, "Discard another study's journal or file at the output path");
  sub->add_option("--progress", args->progress, "Progress display: auto (a line on a terminal), bar, log, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv, OutputFormat::kJson,
                                        OutputFormat::kHtml}, "Table on stdout");
  return [args] { return run_reliability_command(*args); };
}

}  // namespace rths::cli
