// `rths export`: every run of a results file as one row — sample, controller, case, motion, the
// study's plant parameters, J1..J9, then export_trailing_columns() — in CSV or JSON, every double to the bit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rths/io/output_format.hpp"
#include "rths/io/results_file.hpp"

namespace rths {

/// One column of the export: its values for every run, in export order.
struct ExportColumn {
  enum class Kind {
    kLabel,   ///< text: controller, case, motion, status
    kCount,   ///< a whole number: sample
    kNumber,  ///< a double; NaN where a run has none (CSV "nan", JSON null)
    kMargin,  ///< a double that may be infinite (JSON "inf"/"-inf"): stability and delay margins
  };
  std::string name;
  Kind kind = Kind::kNumber;
  std::vector<std::string> labels;  ///< kLabel
  std::vector<double> numbers;      ///< the others
};

/// The columns after J1..J9, in order, with their kinds: status, force_margin, peak_command,
/// command_margin, stability_margin, delay_margin_ms, margin_basis, delay_tolerance_ms,
/// delay_tolerance_capped. export_columns adds them from this list; `rths export --help` names them.
const std::vector<std::pair<std::string, ExportColumn::Kind>>& export_trailing_columns();

/// The export's columns — sample, controller, case, motion, the study's plant parameters,
/// J1..J9, status, force_margin, peak_command, command_margin, stability_margin,
/// delay_margin_ms — one value per run, sorted as export_runs sorts its rows. The one list of
/// them: export_runs formats it, and the MEX reads it directly.
std::vector<ExportColumn> export_columns(const ResultsFile& results);

/// The rows, sorted by sample, then controller, case and motion (study order). CSV: a header
/// line, then one line per run ("nan" for NaN). JSON: an array of objects with the same keys
/// (null for NaN). Throws InputError for another format.
std::string export_runs(const ResultsFile& results, OutputFormat format);

/// export_runs(results, OutputFormat::kCsv).
std::string export_csv(const ResultsFile& results);

}  // namespace rths
