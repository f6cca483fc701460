// Plants from a file (`method = "file"`, `design = "plants.csv"`): a design made elsewhere
// (OpenTURNS, SALib, UQpy) or plants identified in the lab, one row per sample. CSV with a header
// of plant parameter names (`rths parameters`), values in their declared units; the parameters
// the file does not name keep their nominal values. docs/study-format.md, "Plants from a file".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rths {

struct DesignFile {
  std::vector<std::string> columns;       ///< plant parameter names, in the file's order
  std::vector<std::vector<double>> rows;  ///< one per sample: a value per column, in its unit

  /// Reads and checks the file. InputError "FILE:LINE:COLUMN: ..." for an unknown or repeated
  /// column, a row with too few or too many cells, an empty or non-numeric cell, or a value
  /// outside its parameter's physical range; "FILE: ..." when it cannot be read or has no rows.
  /// Numbers are read exactly (the shortest representation of a double reads back to it).
  static DesignFile read(const std::filesystem::path& path);
};

}  // namespace rths
