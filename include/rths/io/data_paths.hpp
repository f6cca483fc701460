// Where rths finds the benchmark data it ships (cases and ground-motion records).
#pragma once

#include <filesystem>

namespace rths {

/// The folder holding `benchmark/cases.json` and the records. Looked up, first match wins:
/// the environment variable RTHS_DATA_DIR; `<prefix>/share/rths/data` of an installed rths
/// (relative to the running executable); the source tree's `data/` (for build-tree use).
/// Throws InputError naming every place it looked when none holds the data.
std::filesystem::path data_directory();

}  // namespace rths
