// `rths report RESULTS.h5 --out DIR`: the summary and sensitivity tables (Markdown and LaTeX) and
// every figure of analysis/ in one folder, ready for a paper draft.
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "commands.hpp"
#include "report_html.hpp"
#include "rths/stability/stability_study.hpp"
#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/io/text_file.hpp"
#include "rths/campaign/results_so_far.hpp"
#include "rths/stats/ranking.hpp"
#include "rths/stats/sensitivity.hpp"
#include "rths/simulation/criteria.hpp"
#include "rths/reliability/reliability_tables.hpp"
#include "rths/stats/summary.hpp"
#include "rths/tune/tune_summary.hpp"

namespace rths::cli {
namespace {

struct ReportArgs {
  std::string results;
  std::string out;
  int bootstrap = 1000;
  int jobs = 0;  // figure processes at once; 0: one per core
  bool no_figures = false;
  std::string rank = "J4";       // what the page opens on (results files)
  std::string rank_by = "mean";
};

std::string python() {
  if (const char* env = std::getenv("RTHS_PYTHON")) return env;
  std::error_code ec;
  return std::filesystem::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void write_file(const std::filesystem::path& p, const std::string& text) { write_text_file(p, text, "report file"); }

/// The end of every report: index.html, and README.md listing the files (it among them).
void finish_report(const std::filesystem::path& out, std::string index, const HtmlReport& html) {
  write_html_report(out, html);
  index += "- `index.html`: all of it on one page, for a browser\n";
  write_file(out / "README.md", index);
}

/// Runs an analysis script; on failure, InputError with the script's own last lines of error
/// output. Only a missing module is reported as missing packages.
void run_script(const std::filesystem::path& dir, const std::string& script, const std::string& args) {
  char log_name[] = "/tmp/rths-report-XXXXXX";
  const int fd = ::mkstemp(log_name);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for " + script + "'s messages");
  ::close(fd);
  const std::filesystem::path log(log_name);
  const std::string cmd = quote(python()) + " " + quote((dir / script).string()) + " " + args + " 2>" + quote(log.string());
  const int status = std::system(cmd.c_str());
  std::string errors;
  {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    errors = text.str();
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (status == 0) {
    fmt::print(stderr, "{}", errors);  // warnings, if any
    return;
  }
  // The last lines say what went wrong (a traceback ends with the exception).
  std::vector<std::string> lines;
  std::istringstream in(errors);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  std::string tail;
  for (std::size_t i = lines.size() > 6 ? lines.size() - 6 : 0; i < lines.size(); ++i) tail += "\n  " + lines[i];
  const bool missing_module = errors.find("ModuleNotFoundError") != std::string::npos ||
                              errors.find("ImportError") != std::string::npos || status == 127 * 256;
  const std::string advice =
      missing_module ? "\nThe figures need Python 3 with h5py, numpy and matplotlib: apt-get install python3-h5py "
                       "python3-numpy python3-matplotlib (or set RTHS_PYTHON); use --no-figures for the tables alone"
                     : "";
  throw std::runtime_error(fmt::format("{} failed (exit status {}){}{}", script,
                                       WIFEXITED(status) ? WEXITSTATUS(status) : status,
                                       tail.empty() ? "" : ":" + tail, advice));
}

/// The report of a tuning file (rths tune): its tables and figures.
int run_tune_report(const ReportArgs& a) {
  const TuneFile t = TuneFile::read(a.results);
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  write_file(out / "tune.md", render(tune_tables(t, TableFormat::kMarkdown), TableFormat::kMarkdown));
  write_file(out / "tune.tex", render(tune_tables(t, TableFormat::kLatex), TableFormat::kLatex));
  write_file(out / "tune.csv", render(tune_tables(t, TableFormat::kCsv), TableFormat::kCsv));
  std::string index = fmt::format(
      "# Report: tuning of {} (study {})\n\nFrom `{}`: {} evaluations of {} ({}), validation on {} fresh plants; "
      "rths {} {}.\n\n"
      "- `tune.md`, `tune.tex`, `tune.csv`: the search, the best parameters, the validation and paired comparisons\n",
      t.controller, t.study_name, a.results, t.evaluations.size(), t.objective, t.algorithm, t.validation_samples,
      t.rths_version, t.git_commit);
  if (!a.no_figures) {
    run_script(analysis_directory(), "plot_tune.py", quote(a.results) + " --out " + quote((out / "figures").string()));
    index += "- `figures/tune_objective.{png,pdf}`: the objective by evaluation (infeasible sets marked, best so far)\n"
             "- `figures/tune_parameters.{png,pdf}`: the evaluated parameter sets over the parameter plane\n";
  }
  HtmlReport html;
  html.title = fmt::format("Tuning of {} (study {})", t.controller, t.study_name);
  html.facts = {{"tuning file", a.results},
                {"objective", t.objective},
                {"search", fmt::format("{} evaluations, {} (seed {}), {} plants x {} cases x {} motions", t.evaluations.size(),
                                       t.algorithm, t.seed, t.samples, t.cases.size(), t.motions.size())},
                {"study hash", t.study_hash},
                {"made by", fmt::format("rths {} ({}), {}", t.rths_version, t.git_commit, t.created_utc)}};
  html.tables = {{"Tables", tune_tables(t, TableFormat::kHtml)}};
  html.settings = t.study_text;
  finish_report(out, index, html);
  fmt::print(stderr, "rths: report of the tuning of '{}' (study '{}') in {}\n", t.controller, t.study_name, out.string());
  return 0;
}

/// The report of a reliability file (rths reliability): its tables and figures.
int run_reliability_report(const ReportArgs& a) {
  const ReliabilityFile f = ReliabilityFile::read(a.results);
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  for (const auto& [name, format] : {std::pair{"reliability.md", TableFormat::kMarkdown}, {"reliability.tex", TableFormat::kLatex},
                                     {"reliability.csv", TableFormat::kCsv}}) {
    write_file(out / name, render(reliability_tables(f), format));
  }
  std::string index = fmt::format(
      "# Report: reliability of study {} by {}\n\nFrom `{}` ({} estimates; rths {} {}).\n\n"
      "- `reliability.md`, `reliability.tex`, `reliability.csv`: P_f per controller, case and motion with its CoV or "
      "interval, runs and beta\n",
      f.study_name, f.method, a.results, f.estimates.size(), f.rths_version, f.git_commit);
  if (!a.no_figures) {
    run_script(analysis_directory(), "plot_reliability.py", quote(a.results) + " --out " + quote((out / "figures").string()));
    index += "- `figures/reliability_probability.{png,pdf}`: P_f per controller on a log axis, with its uncertainty\n"
             "- `figures/reliability_levels_<i>.{png,pdf}`: subset simulation's levels of estimate i over the two "
             "parameters its chains moved most\n"
             "- `figures/reliability_points.{png,pdf}`: FORM's design points or the worst points (when computed)\n";
  }
  HtmlReport html;
  html.title = fmt::format("Reliability of study {} by {}", f.study_name, f.method);
  html.facts = {{"reliability file", a.results},
                {"estimates", std::to_string(f.estimates.size())},
                {"study hash", f.study_hash},
                {"made by", fmt::format("rths {} ({}), {}", f.rths_version, f.git_commit, f.created_utc)}};
  html.tables = {{"Probability of failure", reliability_tables(f)}};
  html.settings = f.study_text;
  finish_report(out, index, html);
  fmt::print(stderr, "rths: report of the reliability of study '{}' in {}\n", f.study_name, out.string());
  return 0;
}

/// The report of a stability file (rths stability): its tables, the stability boundary per
/// controller and case, and the margins' distributions.
int run_stability_report(const ReportArgs& a) {
  const StabilityFile f = StabilityFile::read(a.results);
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  for (const auto& [name, format] : {std::pair{"stability.md", TableFormat::kMarkdown}, {"stability.tex", TableFormat::kLatex},
                                     {"stability.csv", TableFormat::kCsv}}) {
    write_file(out / name, render(stability_file_tables(f), format));
  }
  std::string index = fmt::format(
      "# Report: stability of study {}\n\nFrom `{}` ({} plants per controller and case, seed {}; rths {} {}).\n\n"
      "- `stability.md`, `stability.tex`, `stability.csv`: P(unstable) per controller and case with its exact interval, "
      "the margins' medians, the least stable plants\n",
      f.study_name, a.results, f.samples, f.seed, f.rths_version, f.git_commit);
  if (!a.no_figures) {
    run_script(analysis_directory(), "plot_stability.py", quote(a.results) + " --out " + quote((out / "figures").string()));
    index += "- `figures/stability_boundary_<label>_case<k>.{png,pdf}`: the entry's plants in case k over the two "
             "parameters that move their distance to instability most, the unstable ones marked, the boundary drawn\n"
             "- `figures/stability_margins_<label>.{png,pdf}`: the distributions of stability_margin and delay_margin_ms\n";
  }
  HtmlReport html;
  html.title = fmt::format("Stability of study {}", f.study_name);
  html.facts = {{"stability file", a.results},
                {"plants", fmt::format("{} per controller and case (Monte Carlo, seed {})", f.samples, f.seed)},
                {"study hash", f.study_hash},
                {"made by", fmt::format("rths {} ({}), {}", f.rths_version, f.git_commit, f.created_utc)}};
  html.tables = {{"Stability of the linearised loop", stability_file_tables(f)}};
  html.settings = f.study_text;
  finish_report(out, index, html);
  fmt::print(stderr, "rths: report of the stability of study '{}' in {}\n", f.study_name, out.string());
  return 0;
}

int run_report(const ReportArgs& a) {
  std::error_code ec;
  if (std::filesystem::exists(a.results, ec) && TuneFile::is_tune_file(a.results)) return run_tune_report(a);
  if (std::filesystem::exists(a.results, ec) && ReliabilityFile::is_reliability_file(a.results)) {
    return run_reliability_report(a);
  }
  if (std::filesystem::exists(a.results, ec) && StabilityFile::is_stability_file(a.results)) return run_stability_report(a);
  const ResultsFile r = read_results_so_far(a.results);
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  // The figures read an HDF5 file: for a study that is running or was interrupted, the runs so
  // far are written into the report's folder for them.
  std::string source = a.results;
  if (!r.complete) {
    source = (out / "results-so-far.h5").string();
    r.write(source);
  }
  write_file(out / "summary.md", render(summary_tables(r, TableFormat::kMarkdown), TableFormat::kMarkdown));
  write_file(out / "summary.tex", render(summary_tables(r, TableFormat::kLatex), TableFormat::kLatex));
  write_file(out / "summary.csv", render(summary_tables(r, TableFormat::kCsv), TableFormat::kCsv));
  const Table convergence = convergence_table_all(r);
  const bool monte_carlo = !convergence.rows.empty();
  if (monte_carlo) write_file(out / "convergence.csv", render({convergence}, TableFormat::kCsv));
  const auto sensitivity = sensitivity_tables(r, a.bootstrap);
  write_file(out / "sensitivity.md", render(sensitivity, TableFormat::kMarkdown));
  write_file(out / "sensitivity.tex", render(sensitivity, TableFormat::kLatex));
  std::string index = fmt::format(
      "# Report: study {}{}\n\nFrom `{}` ({} samples, {} sampling, seed {}; rths {} {}, numerics version {}).\n\n"
      "- `summary.md`, `summary.tex`, `summary.csv`: statistics of {} per controller, case and motion "
      "(the .tex adds the paper-layout tables; booktabs)\n"
      "- `sensitivity.md`, `sensitivity.tex`: Spearman and partial rank correlations{}\n",
      r.study_name,
      r.complete ? "" : fmt::format(" (partial: {} of {} runs; runs so far in `results-so-far.h5`)", r.runs_done(), r.run_index().num_runs()),
      a.results, r.num_samples, r.method, r.seed, r.rths_version, r.git_commit, r.numerics_version, criteria_span_text(),
      r.saltelli_base ? ", Sobol indices" : "");
  if (!a.no_figures) {
    // One script draws them all, a.jobs figures at a time (analysis/report_figures.py).
    std::string args = quote(source) + " --out " + quote((out / "figures").string());
    if (a.jobs > 0) args += fmt::format(" --jobs {}", a.jobs);
    // Histories are written with the complete results (replayed at the end of the run).
    if (r.complete) args += " --histories";
    if (monte_carlo) args += " --convergence " + quote((out / "convergence.csv").string());
    run_script(analysis_directory(), "report_figures.py", args);
    if (monte_carlo) {
      index += "- `convergence.csv`, `figures/convergence_J2`, `figures/convergence_J4`: the 95 % CI half-width of each "
               "mean against the number of samples (was N enough?)\n";
    }
    index += "- `figures/box_J*.{png,pdf}`, `figures/ecdf_J*`: distributions of each criterion, nominal plant marked\n"
             "- `figures/parameters_J*`: each criterion against each varying plant parameter\n"
             "- `figures/delay_tolerance_<c>.{png,pdf}` (a study with [stability] delay_tolerance): per case, the "
             "distributions of delay_tolerance_ms (simulated) and delay_margin_ms (linearised)\n"
             "- `figures/<controller>_<case>_<motion>_sample_<i>_*`: kept time histories (floors, tracking, SMC)\n";
  }
  HtmlReport html;
  html.title = "Study " + r.study_name;
  html.facts = {{"results file", a.results},
                {"runs", r.complete ? fmt::format("{} (complete)", r.run_index().num_runs())
                                    : fmt::format("{} of {} (partial)", r.runs_done(), r.run_index().num_runs())},
                {"plants", fmt::format("{} samples, {} sampling, seed {}", r.num_samples, r.method, r.seed)},
                {"study hash", r.study_hash},
                {"run by", fmt::format("rths {} ({}, numerics version {}), started {}{}", r.rths_version, r.git_commit,
                                       r.numerics_version, r.started_at,
                                       r.finished_at.empty() ? "" : ", finished " + r.finished_at)}};
  for (const auto& w : r.warnings) html.facts.emplace_back("warning", w);
  // The page opens on the comparison: the ranking, the ranked criterion's box plots, the run
  // outcomes and the stability margins; the full statistics and the rest follow, collapsed.
  const auto quantity = parse_run_quantity(a.rank);
  if (!quantity) throw InputError("--rank '" + a.rank + "': expected " + run_quantity_names_text());
  const RankingOptions ranking{*quantity, a.rank_by == "p95" ? RankBy::kP95 : RankBy::kMean, {}};
  std::vector<Table> lead = {ranking_table(r, ranking), outcomes_table(r)};
  for (auto& t : stability_tables(r)) lead.push_back(std::move(t));
  html.lead = {{"Comparison of the controllers: " + quantity->name() + " ranked by " + rank_statistic_name(ranking), lead}};
  if (quantity->kind == RunQuantity::Kind::kCriterion) {
    html.lead_figures = {fmt::format("box_J{}.png", quantity->criterion + 1), fmt::format("ecdf_J{}.png", quantity->criterion + 1)};
  }
  html.tables = {{"Statistics", summary_tables(r, TableFormat::kHtml)}, {"Sensitivity", sensitivity}};
  html.settings = r.study_text;
  finish_report(out, index, html);
  fmt::print(stderr, "rths: report of study '{}' in {}\n", r.study_name, out.string());
  return 0;
}

}  // namespace

Command add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand(
      "report", "Summary and sensitivity tables (Markdown, LaTeX) and all figures of a results file in one folder; "
                "for a tuning file (rths tune), its tables and the figures of the search");
  sub->add_option("results", args->results, "Results file or tuning file (.h5)")->required();
  sub->add_option("--out", args->out, "Output folder (created)")->required();
  sub->add_option("--bootstrap", args->bootstrap, "Bootstrap resamples for Sobol intervals")->capture_default_str()
      ->check(CLI::Range(10, 100000));
  sub->add_flag("--no-figures", args->no_figures, "Tables only (no Python needed)");
  sub->add_option("--rank", args->rank, "The J or margin the page opens on: the controllers ranked (rths summary --rank)")
      ->capture_default_str();
  sub->add_option("--rank-by", args->rank_by, "mean or p95 (as rths summary --rank-by)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mean", "p95"}));
  sub->add_option("--jobs", args->jobs, "Figures drawn at once, one process each (default: one per core)")
      ->check(CLI::Range(1, 1024));
  return [args] { return run_report(*args); };
}

}  // namespace rths::cli
