// The statistics tables of a results file (`rths summary`): per controller × case × motion and
// per J, and the paired comparison of two controllers.
#pragma once

#include <string>
#include <vector>

#include "rths/io/results_file.hpp"
#include "rths/io/table.hpp"

namespace rths {

/// Long table (one row per controller, case, motion, J: n, non-ok, mean, std, min, p5, p50,
/// p95, max, 95 % CI of the mean), and for LaTeX also the paper-layout tables (rows case ×
/// controller, columns J1–J9: mean ± std per motion, and the nominal sample's values).
std::vector<Table> summary_tables(const ResultsFile& results, TableFormat format);

/// Per case, motion and J: share of samples where A has the lower J, mean difference A − B and
/// its 95 % CI. Throws InputError when a label is not in the file.
std::vector<Table> comparison_tables(const ResultsFile& results, const std::string& a, const std::string& b);

/// One row per run: sample, controller, case, motion, a3, beta1, beta2, ke, J1..J9, status,
/// sorted by sample, controller, case, motion; numbers printed to round-trip exactly.
std::string export_csv(const ResultsFile& results);

}  // namespace rths
