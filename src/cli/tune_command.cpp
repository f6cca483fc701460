// `rths tune STUDY.toml`: robust tuning of one controller entry over the study's plants
// (its [tune] table), with an out-of-sample check; resumable.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/error.hpp"
#include "rths/io/text_file.hpp"
#include "rths/tune/tune_summary.hpp"
#include "rths/tune/best_study.hpp"
#include "rths/tune/tuner.hpp"

namespace rths::cli {
namespace {

struct TuneArgs {
  std::string study;
  std::string output;
  std::string best_study;
  int threads = 0;
  bool overwrite = false;
  std::string progress = "auto";
  std::string format = "text";
};

bool same_folder(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a.empty() ? "." : a), ec);
  const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b.empty() ? "." : b), ec);
  return ca == cb;
}

/// Writes the best study whole or not at all (temporary file, then rename).
void write_best_study(const Study& study, const TuneFile& tuning, const std::filesystem::path& path) {
  // Files the study names (cases, motions, plug-ins) are relative to its folder: so is the copy.
  if (!study.named_files().empty() && !same_folder(study.path.parent_path(), path.parent_path())) {
    throw InputError("--best-study '" + path.string() + "': the study names files relative to its folder ('" +
                     study.path.parent_path().string() + "'); write the best study in that folder");
  }
  const std::filesystem::path results_dir = study.output.parent_path();
  const std::filesystem::path results = results_dir / (path.stem().string() + ".h5");
  const std::string text = best_study_text(study, tuning, results);
  write_text_file(path, text, "best study");
  fmt::print(stderr, "rths: best study in {} (entry [controllers.\"{}\"]); run it with: rths run {}\n", path.string(),
             tuned_label(tuning.controller), path.string());
}

int run_tune_command(const TuneArgs& a) {
  const Study study = Study::from_file(a.study);
  print_study_messages(study);
  if (!study.tune) throw InputError("study file '" + a.study + "' has no [tune] table (see docs/study-format.md, \"Robust tuning\")");
  TuneOptions o;
  o.threads = a.threads;
  o.output = a.output;
  o.overwrite = a.overwrite;
  o.progress = a.progress == "bar"    ? ProgressMode::kBar
               : a.progress == "log"  ? ProgressMode::kLog
               : a.progress == "none" ? ProgressMode::kNone
                                      : ProgressMode::kAuto;
  const auto& t = *study.tune;
  fmt::print(stderr,
             "rths: tuning '{}' of study '{}' for {}: {} evaluations of {} runs ({} plants x {} cases x {} motions), {}\n",
             t.controller, study.name, t.objective.text(), t.budget,
             study.num_samples() * study.cases.size() * study.motions.size(), study.num_samples(), study.cases.size(),
             study.motions.size(), t.algorithm());
  const TuneFile result = run_tune(study, o);
  const auto format = format_of(a.format);
  fmt::print("{}", render(tune_tables(result, format), format));
  const std::filesystem::path output = a.output.empty() ? default_tune_output(study) : std::filesystem::path(a.output);
  fmt::print(stderr, "rths: tuning in {}\n", output.string());
  if (!result.best_evaluation().feasible) {
    fmt::print(stderr, "rths: warning: no evaluated parameter set was feasible (every one had runs not ok)\n");
  }
  if (!a.best_study.empty()) write_best_study(study, result, a.best_study);
  return 0;
}

}  // namespace

Command add_tune_command(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand(
      "tune",
      "Robust tuning: search a controller's parameters for the best objective over all of the study's plants, "
      "cases and motions (the study's [tune] table, docs/study-format.md), then check the original and the tuned "
      "parameters on fresh plants. Re-running the same command resumes an interrupted tuning; a second rths tune of the same study and output is refused while the first runs.\n"
      "Exit status: 0 done, 1 a failure while running (re-run to resume), 2 bad input.");
  sub->add_option("study", args->study, "Study file with a [tune] table (.toml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--output", args->output, "Tuning file (default: the study's output with .tune.h5)");
  sub->add_option("--best-study", args->best_study,
                  "Also write a study file for rths run: the study without [tune], plus [controllers.\"<LABEL>-tuned\"]");
  sub->add_option("--threads", args->threads, "Worker threads (0 = all the CPUs this process may use: its affinity mask and cgroup quota)")->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_flag("--overwrite", args->overwrite, "Replace another study's tuning (and journal) at the output path");
  sub->add_option("--progress", args->progress, "Progress display: auto (bar on a terminal), bar, log, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "bar", "log", "none"}));
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv, OutputFormat::kJson,
                                        OutputFormat::kHtml}, "Tables on stdout");
  return [args] { return run_tune_command(*args); };
}

}  // namespace rths::cli
