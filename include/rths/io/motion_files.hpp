// Readers for ground-motion files. Each returns (time s, acceleration m/s²) columns and throws
// InputError naming the file, line (or variable) and what was expected.
#pragma once

#include <filesystem>
#include <vector>

namespace rths {

struct MotionColumns {
  std::vector<double> time_s;
  std::vector<double> accel_mps2;
};

/// Two-column text: separators comma, semicolon, tab or spaces; an optional non-numeric header
/// line first; blank lines and lines starting with '#' ignored.
MotionColumns read_motion_text(const std::filesystem::path& path);

/// PEER NGA .AT2: four header lines (the fourth gives NPTS and DT), then accelerations in g,
/// any number per line. Converted to m/s² with g = 9.80665.
MotionColumns read_motion_at2(const std::filesystem::path& path);

/// MATLAB .mat (v5/v7/v7.3 via matio): the one real double 2×N or N×2 matrix in the file (or,
/// when there are several, the one whose name ends in "Accel"): time and acceleration.
MotionColumns read_motion_mat(const std::filesystem::path& path);

}  // namespace rths
