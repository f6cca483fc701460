// `rths stability STUDY.toml`: the linear stability analysis of many plants per controller entry
// × case (docs/model.md §13), no simulation, into a stability file; its table on stdout.
#include <algorithm>
#include <fmt/core.h>

#include <unistd.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/error.hpp"
#include "rths/stability/stability_study.hpp"
#include "util/interruption.hpp"

namespace rths::cli {
namespace {

struct StabilityArgs {
  std::string study;
  std::uint64_t samples = 1000000;
  std::string output;
  int threads = 0;
  std::optional<std::uint64_t> seed;
  bool no_delay_margin = false;
  std::string progress = "auto";
  std::string format = "text";
};

int run_stability_command(const StabilityArgs& a) {
  const Study study = Study::from_file(a.study);
  print_study_messages(study);
  StabilityStudyOptions o;
  o.samples = a.samples;
  o.seed = a.seed;
  o.threads = a.threads;
  o.delay_margin = !a.no_delay_margin;
  const bool bar = a.progress == "bar" || (a.progress == "auto" && isatty(STDERR_FILENO));
  double last_log = -1e9;
  if (a.progress != "none") {
    o.progress = [&](std::uint64_t done, std::uint64_t total, double s) {
      if (!bar && s - last_log < 5.0 && done != total) return;
      last_log = s;
      const double eta = done ? s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
      const std::string line = fmt::format("rths: {} of {} plants analysed, {:.0f} plants/s, {:.0f} s, ETA {:.0f} s", done,
                                           total, s > 0.0 ? static_cast<double>(done) / s : 0.0, s, eta);
      if (bar) {
        fmt::print(stderr, "\r{:<90}", line);
      } else {
        fmt::print(stderr, "{}\n", line);
      }
    };
  }
  const std::filesystem::path output = a.output.empty() ? default_stability_output(study) : std::filesystem::path(a.output);
  fmt::print(stderr, "rths: stability of study '{}': {} plants x {} controllers x {} cases{}\n", study.name, a.samples,
             study.controllers.size(), study.cases.size(), o.delay_margin ? ", with delay margins" : "");
  interruption::install_handlers();
  StabilityFile f;
  try {
    f = run_stability_study(study, o);
  } catch (const std::runtime_error& e) {
    if (!interruption::requested()) throw;
    fmt::print(stderr, "\nrths: interrupted by {}; nothing written\n", interruption::signal_name(interruption::signal_number()));
    return 128 + interruption::signal_number();
  }
  if (bar && a.progress != "none") fmt::print(stderr, "\n");
  if (!output.parent_path().empty()) std::filesystem::create_directories(output.parent_path());
  f.write(output);
  for (const auto& g : f.groups) {
    if (g.failed) fmt::print(stderr, "rths: warning: {} case {}: {} plants without margins ({})\n", g.controller, g.case_name, g.failed, g.first_failure);
  }
  fmt::print("{}", render(stability_file_tables(f), format_of(a.format)));
  // Where a margin is not exact, say what it is and what measures the test itself.
  std::vector<std::string> noted;
  for (const auto& g : f.groups) {
    std::uint8_t basis = margin_basis::kUnknown;
    for (auto b : g.margin_basis) basis = b != margin_basis::kUnknown ? b : basis;
    if (basis == margin_basis::kExact || basis == margin_basis::kUnknown ||
        std::find(noted.begin(), noted.end(), g.controller) != noted.end()) {
      continue;
    }
    noted.push_back(g.controller);
    fmt::print(stderr,
               "rths: note: {}'s margins are {} (docs/model.md section 13): a small-signal view {}, which the "
               "delay a run tolerates can differ from several times over; [stability] delay_tolerance = true "
               "records delay_tolerance_ms, by simulation\n",
               g.controller, margin_basis_text(basis),
               (basis & margin_basis::kFrozen) != 0 ? "with the adaptation held at its initial values" : "at rest");
  }
  fmt::print(stderr, "rths: stability in {} ({:.1f} s)\n", output.string(), f.seconds);
  return 0;
}

}  // namespace

Command add_stability_command(CLI::App& app) {
  auto args = std::make_shared<StabilityArgs>();
  CLI::App* sub = app.add_subcommand(
      "stability",
      "The linearised loop's stability of many plants drawn from the study's distributions, per controller entry x "
      "case (docs/model.md section 13): P(unstable) with its exact interval, the distributions of stability_margin "
      "(1/s) and delay_margin_ms, the least stable plants. No simulation.\n"
      "Exit status: 0 done, 1 a failure, 2 bad input, 128+N interrupted by signal N (nothing written).");
  sub->add_option("study", args->study, "Study file (.toml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--samples", args->samples, "Plants per controller entry and case (Monte Carlo)")->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  sub->add_option("--output", args->output, "Stability file (default: the study's output with .stability.h5)");
  sub->add_option("--threads", args->threads, "Worker threads (0 = all the CPUs this process may use: its affinity mask and cgroup quota)")->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_option("--seed", args->seed, "The plants' seed (default: the study's; plant i is its Monte Carlo sample i)");
  sub->add_flag("--no-delay-margin", args->no_delay_margin, "stability_margin only (about 4x faster)");
  sub->add_option("--progress", args->progress, "Progress display: auto (a line on a terminal), bar, log, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv,
                                        OutputFormat::kJson, OutputFormat::kHtml}, "Tables on stdout");
  return [args] { return run_stability_command(*args); };
}

}  // namespace rths::cli
