// Readers for ground-motion files. Each returns (time s, acceleration m/s²) columns and throws
// InputError naming the file, line (or variable) and what was expected.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rths {

struct MotionColumns {
  std::vector<double> time_s;
  std::vector<double> accel_mps2;
  /// What the reader passed over, once each, "motion file 'F': skipped header line 1: '...'"
  /// (the commands print them as warnings): nothing of the data is ever skipped silently.
  std::vector<std::string> notes;
};

/// Two-column text: separators comma, semicolon, tab or blanks; '.' the decimal point; blank
/// lines and lines starting with '#' ignored. The first other line may be a header when it
/// cannot be read as numbers in any locale (a field with a letter that is no number, such as
/// "time"): it is skipped with a note. Any other line that is not two finite numbers is an
/// error naming the line and, where it can tell, the cause (decimal commas, a second header,
/// text among the data).
MotionColumns read_motion_text(const std::filesystem::path& path);

/// PEER NGA .AT2: four header lines (the fourth gives NPTS and DT), then accelerations in g,
/// any number per line, separated by blanks ('.' the decimal point: a comma is an error).
/// Converted to m/s² with g = 9.80665.
MotionColumns read_motion_at2(const std::filesystem::path& path);

/// MATLAB .mat (v5/v7/v7.3 via matio): the one real double 2×N or N×2 matrix in the file (or,
/// when there are several, the one whose name ends in "Accel"): time and acceleration. Other
/// such matrices passed over are named in a note.
MotionColumns read_motion_mat(const std::filesystem::path& path);

}  // namespace rths
