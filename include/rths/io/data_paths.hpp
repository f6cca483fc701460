// Where rths finds what it ships besides its code: the benchmark data (cases and ground-motion
// records) and the analysis scripts that draw the figures. An installed rths keeps them under
// `<prefix>/share/rths/`, found from the running executable or from librths.so itself, so that a
// moved install tree, the Python package (whose executable is python) and the MEX find them too.
#pragma once

#include <filesystem>

namespace rths {

/// The directory librths.so was loaded from.
std::filesystem::path library_directory();

/// The folder holding `benchmark/cases.json` and the records. Looked up, first match wins:
/// the environment variable RTHS_DATA_DIR; `share/rths/data` beside the running executable's
/// `bin/` and beside librths.so's `lib/` (an install tree, or the pip package's); the source
/// tree's `data/` (for build-tree use). Throws InputError naming every place it looked when none
/// holds the data.
std::filesystem::path data_directory();

/// The folder of the analysis scripts (plot_distributions.py ...): RTHS_ANALYSIS_DIR, then
/// `share/rths/analysis` as data_directory() looks, then the source tree's `analysis/`. Throws
/// InputError naming every place it looked.
std::filesystem::path analysis_directory();

}  // namespace rths
