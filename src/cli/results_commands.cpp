// `rths summary` and `rths export`: statistics tables and per-run CSV from a results file.
#include <fmt/core.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/error.hpp"
#include "rths/io/run_export.hpp"
#include "rths/io/text_file.hpp"
#include "rths/campaign/results_so_far.hpp"
#include "rths/stats/sensitivity.hpp"
#include "rths/reliability/reliability_tables.hpp"
#include "rths/stability/stability_study.hpp"
#include "rths/simulation/criteria.hpp"
#include "rths/stats/ranking.hpp"
#include "rths/stats/statistic.hpp"
#include "rths/stats/summary.hpp"

namespace rths::cli {
namespace {

/// "status,force_margin,...": the export's columns after J1..J9, from the list export_columns uses.
std::string trailing_export_columns() {
  std::string out;
  for (const auto& [name, kind] : export_trailing_columns()) out += (out.empty() ? "" : ",") + name;
  return out;
}

struct SummaryArgs {
  std::string results;
  std::string format = "text";
  std::string compare;
  std::vector<std::string> thresholds;
  std::string convergence;
  std::string rank;
  std::string rank_by = "mean";
  bool include_not_ok = false;
};

int run_summary(const SummaryArgs& a) {
  if (StabilityFile::is_stability_file(a.results)) {  // rths stability's file: its own tables
    fmt::print("{}", render(stability_file_tables(StabilityFile::read(a.results)), format_of(a.format)));
    return 0;
  }
  if (ReliabilityFile::is_reliability_file(a.results)) {  // rths reliability's file: its own tables
    const auto format = format_of(a.format);
    fmt::print("{}", render(reliability_tables(ReliabilityFile::read(a.results)), format));
    return 0;
  }
  const ResultsFile r = read_results_so_far(a.results);
  const auto format = format_of(a.format);
  const StatisticsRule rule{a.include_not_ok};
  if (!a.rank.empty()) {  // the ranking alone
    const auto quantity = parse_run_quantity(a.rank);
    if (!quantity) throw InputError("--rank '" + a.rank + "': expected " + run_quantity_names_text());
    const RankingOptions options{*quantity, a.rank_by == "p95" ? RankBy::kP95 : RankBy::kMean, rule};
    fmt::print("{}", render({ranking_table(r, options)}, format));
    return 0;
  }
  std::vector<Table> tables = summary_tables(r, format, rule);
  if (!a.compare.empty()) {
    const auto comma = a.compare.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == a.compare.size()) {
      throw InputError("--compare '" + a.compare + "': expected two controller labels, A,B");
    }
    auto more = comparison_tables(r, a.compare.substr(0, comma), a.compare.substr(comma + 1), rule);
    tables.insert(tables.end(), more.begin(), more.end());
  }
  if (!a.thresholds.empty()) {
    std::vector<Threshold> parsed;
    for (const auto& text : a.thresholds) parsed.push_back(parse_threshold(text));
    auto more = exceedance_tables(r, parsed);
    tables.insert(tables.end(), more.begin(), more.end());
  }
  if (!a.convergence.empty()) {
    auto more = convergence_tables(r, parse_criterion_option(a.convergence, "--convergence"));
    tables.insert(tables.end(), more.begin(), more.end());
  }
  fmt::print("{}", render(tables, format));
  return 0;
}

struct ExportArgs {
  std::string results;
  std::string format = "csv";
  std::string output;
};

int run_export(const ExportArgs& a) {
  const ResultsFile r = read_results_so_far(a.results);
  const std::string csv = export_runs(r, format_of(a.format));
  if (!r.complete) {
    fmt::print(stderr, "rths: partial: {} of {} runs (the others have status 'pending')\n", r.runs_done(),
               r.run_index().num_runs());
  }
  if (a.output.empty()) {
    fmt::print("{}", csv);
  } else {
    write_text_file(a.output, csv, "export");
  }
  return 0;
}

struct SensitivityArgs {
  std::string results;
  std::string format = "text";
  int bootstrap = 1000;
};

int run_sensitivity(const SensitivityArgs& a) {
  const ResultsFile r = read_results_so_far(a.results);
  fmt::print("{}", render(sensitivity_tables(r, a.bootstrap), format_of(a.format)));
  return 0;
}

}  // namespace

Command add_sensitivity_command(CLI::App& app) {
  auto args = std::make_shared<SensitivityArgs>();
  CLI::App* sub = app.add_subcommand(
      "sensitivity",
      "Which plant parameter drives each J: per controller x case x motion x J, Spearman rank correlation and "
      "partial rank correlation (PRCC) of every varying parameter, with p-values; for studies with "
      "method = \"saltelli\", first-order and total Sobol indices with bootstrap 95 % intervals.");
  sub->add_option("results", args->results, "Results file (.h5)")->required();
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv, OutputFormat::kJson,
                                        OutputFormat::kHtml});
  sub->add_option("--bootstrap", args->bootstrap, "Bootstrap resamples for the Sobol intervals")
      ->capture_default_str()->check(CLI::Range(10, 100000));
  return [args] { return run_sensitivity(*args); };
}

Command add_summary_command(CLI::App& app) {
  auto args = std::make_shared<SummaryArgs>();
  CLI::App* sub = app.add_subcommand(
      "summary",
      "Statistics of " + criteria_span_text() + " per controller x case x motion: n, runs not ok, " +
          summary_statistics_text() +
          "; J statistics are over the runs that finished ok, the others counted in the run outcomes table "
          "(force limit, diverged, error, failure share with its interval, smallest margins). LaTeX adds the "
          "paper-layout tables (booktabs).");
  sub->add_option("results", args->results, "Results file (.h5) written by rths run")->required();
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv, OutputFormat::kJson,
                                        OutputFormat::kHtml});
  sub->add_option("--compare", args->compare,
                  "A,B: paired comparison of controllers A and B (share of samples where A has the lower J, "
                  "mean and median difference with 95 % CIs, Wilcoxon signed-rank p-value)");
  sub->add_option("--threshold", args->thresholds,
                  "J=VALUE (repeatable, e.g. --threshold J4=10): per controller x case x motion, the share of runs "
                  "with J above VALUE (ms for J1, % otherwise) and its exact Clopper-Pearson 95 % interval; runs that "
                  "did not finish count as above. A margin (force_margin=0.1, command_margin=0.2): the share below")
      ->allow_extra_args(false);
  sub->add_flag("--include-not-ok", args->include_not_ok,
                "Pool the runs that reached the force limit with the ok ones in the J statistics and comparisons");
  sub->add_option("--convergence", args->convergence,
                  "J (e.g. J4): running mean of J and its 95 % CI half-width at n = 8, 16, 32, ... and all samples, per "
                  "controller x case x motion (Monte Carlo designs; for others, why not)");
  sub->add_option("--rank", args->rank,
                  "J or margin (J4, stability_margin, ...): instead of the statistics, the controllers ranked per case "
                  "and motion by --rank-by, each with the statistic's 95 % interval, its failure share and whether it "
                  "differs significantly from the next one (the paired comparison of --compare)");
  sub->add_option("--rank-by", args->rank_by,
                  "mean (over the runs that finished ok; default) or p95 (the bad tail: p95 of a J, p5 of a margin)")
      ->check(CLI::IsMember({"mean", "p95"}));
  return [args] { return run_summary(*args); };
}

Command add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "One row per run: sample,controller,case,motion, the study's plant parameters (a3,beta1,beta2,ke, then any "
      "optional one it samples; `rths parameters`), " + criteria_span_text() + "," + trailing_export_columns() +
      ", sorted by sample, controller, case, motion; numbers round-trip exactly.");
  sub->add_option("results", args->results, "Results file (.h5)")->required();
  add_format_option(sub, args->format, {OutputFormat::kCsv, OutputFormat::kJson}, "Rows");
  sub->add_option("--output,-o", args->output, "Write to this file instead of standard output");
  return [args] { return run_export(*args); };
}

}  // namespace rths::cli
