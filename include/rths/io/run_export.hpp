// `rths export`: every run of a results file as one row — sample, controller, case, motion, the
// study's plant parameters, J1..J9, status, force_margin, peak_command, command_margin — in CSV or JSON, every double to the bit.
#pragma once

#include <string>

#include "rths/io/output_format.hpp"
#include "rths/io/results_file.hpp"

namespace rths {

/// The rows, sorted by sample, then controller, case and motion (study order). CSV: a header
/// line, then one line per run ("nan" for NaN). JSON: an array of objects with the same keys
/// (null for NaN). Throws InputError for another format.
std::string export_runs(const ResultsFile& results, OutputFormat format);

/// export_runs(results, OutputFormat::kCsv).
std::string export_csv(const ResultsFile& results);

}  // namespace rths
