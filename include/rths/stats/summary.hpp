// The statistics tables of a results file (`rths summary`): per controller × case × motion and
// per J, exceedance of thresholds, the paired comparison of two controllers, and convergence.
//
// Every table's title says n, the sampling method and the seed; a results file of a study that
// is still running or was interrupted (ResultsFile::read_partial) gives tables titled
// "partial: X of Y runs" and flagged `partial` (JSON "partial": true).
#pragma once

#include <string>
#include <vector>

#include "rths/io/results_file.hpp"
#include "rths/io/table.hpp"
#include "rths/simulation/run_quantity.hpp"

namespace rths {

/// Which runs the J statistics are over. The rule (docs/results-format.md, every table's
/// caption): over the runs that finished ok; runs not ok are counted in their own columns
/// (force limit, diverged, error) and as the failure share with its interval.
struct StatisticsRule {
  /// `--include-not-ok`: pool the runs that reached the force limit (the only runs not ok that
  /// have J) with the ok ones, as rths before 0.3 did.
  bool include_not_ok = false;
};

/// Long table (one row per controller, case, motion, J: n, non-ok, mean, std, min, p5, p50,
/// p95, max, 95 % CI of the mean; decimals from the CI's half-width), and for LaTeX first the
/// paper-layout tables (per motion, rows case × controller: mean ± std of J1–J5, of J6–J9, and
/// the nominal sample's J1–J9).
std::vector<Table> summary_tables(const ResultsFile& results, TableFormat format, StatisticsRule rule = {});

/// Per controller, case and motion: runs done, their outcomes (ok, force limit, diverged, error),
/// the failure share with its exact interval and the smallest margins (part of summary_tables).
Table outcomes_table(const ResultsFile& results);
/// The stability table of the runs' linearised-loop margins per controller and case (part of
/// summary_tables); none for a file without margins.
std::vector<Table> stability_tables(const ResultsFile& results);

/// `--threshold J4=10`: criterion index 0..8 and the value (J1 in ms, the others in %).
struct Threshold {
  RunQuantity quantity;  ///< a criterion (share above the value) or a margin (share below it)
  double value = 0.0;
};
/// Parses "J<1-9>=<finite number>" or "force_margin=0.1", "command_margin=0.2"; InputError
/// naming the text otherwise.
Threshold parse_threshold(const std::string& text);
/// Parses "J<1-9>" into 0..8; InputError naming `option` and the text otherwise.
int parse_criterion_option(const std::string& text, const std::string& option);

/// One table per threshold: per controller × case × motion, n runs done, how many have J above
/// the threshold (a run that did not finish — diverged or error — counts as above), their share
/// and its exact Clopper–Pearson 95 % interval. Columns (the JSON keys): controller, case,
/// motion, J, threshold, n, above, share above, CI95 low, CI95 high. For a margin the columns
/// are quantity, below and share below (a run that stopped early has a margin below −1).
std::vector<Table> exceedance_tables(const ResultsFile& results, const std::vector<Threshold>& thresholds);

/// Per case, motion and J: pairs, share of samples where A has the lower J, mean difference
/// A − B with its paired-t 95 % CI, median difference with its order-statistic 95 % CI, and
/// the two-sided Wilcoxon signed-rank p-value (exact or normal, said per row). Throws
/// InputError when a label is not in the file.
std::vector<Table> comparison_tables(const ResultsFile& results, const std::string& a, const std::string& b,
                                     StatisticsRule rule = {});

/// `--convergence J4`: per controller × case × motion, the running mean of J over the first n
/// random samples (the nominal sample left out; runs that did not finish skipped) and its 95 %
/// CI half-width (Student t), absolute and relative to the mean, at n = 8, 16, 32, … and at all
/// samples. Latin hypercube and Saltelli designs give one table whose single row says why a
/// partial mean is no estimate there (their first n points are not a design of size n).
std::vector<Table> convergence_tables(const ResultsFile& results, int criterion);
/// The same for every criterion J1–J9 in one table (the report's convergence.csv).
Table convergence_table_all(const ResultsFile& results);


/// "Study S (n = 64, monte-carlo sampling, seed 1)" and, for partial files, "; partial: X of Y
/// runs": the provenance every table title carries.
std::string provenance(const ResultsFile& results);

}  // namespace rths
