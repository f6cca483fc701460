// Structural check of a MATLAB Level 5 (v5/v7) .mat file before matio reads it.
//
// matio allocates what a file's headers claim (a matrix's rank, a name's length, the number of
// cells or struct fields) before it reads the data behind them, and it reads a matrix's flags and
// dimensions even when the element is too short to hold them. A corrupted or hostile file can
// therefore make it ask for gigabytes. check_mat_file() walks the file as the MAT-file format
// defines it (MathWorks, "MAT-File Format", R2021a, chapter 1) and refuses, with an InputError
// naming the file, anything matio would misread:
//   - every top-level element fits in the file; a compressed one inflates (to at most
//     kMaxInflatedBytes) to exactly one whole element;
//   - every array (miMATRIX), at top level or nested in a cell or struct, holds in order an
//     miUINT32 flags element of 8 bytes, an miINT32 dimensions element of 2 to kMaxRank
//     dimensions and an miINT8 name, each inside the array's bytes; its sub-elements do not run
//     past it;
//   - a numeric or char array claims no more values than its bytes can hold;
//   - a cell or struct array holds one whole array per cell or per element and field (each takes
//     at least 8 bytes), checked in turn, to a nesting depth of at most kMaxDepth.
// Files in the HDF5-based v7.3 format are left to matio (HDF5 checks its own structure).
#pragma once

#include <cstddef>
#include <filesystem>

namespace rths::mat_file {

inline constexpr std::size_t kMaxInflatedBytes = std::size_t{256} << 20;  // one compressed variable
inline constexpr std::size_t kMaxRank = 64;                               // dimensions of an array
inline constexpr int kMaxDepth = 32;                                      // cells in cells in ...

/// Throws InputError ("<what> '<path>': ...") when the file is not a MATLAB file or its structure
/// is inconsistent as listed above; returns normally for v7.3 files.
void check_mat_file(const std::filesystem::path& path, const char* what = "MATLAB file");

}  // namespace rths::mat_file
