// The MATLAB readers on matio, in the module librths_formats.so (io/formats_module.hpp): matio
// links HDF5 (for v7.3 files). librths's read_mat_matrices and read_motion_mat run
// mat_file::check_mat_file first, then call these through the module's table.
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "io/formats_module.hpp"
#include "rths/error.hpp"

namespace rths::formats {
namespace {

using MatPtr = std::unique_ptr<mat_t, decltype(&Mat_Close)>;
using VarPtr = std::unique_ptr<matvar_t, decltype(&Mat_VarFree)>;

/// Opens the file read-only; InputError `unreadable` when matio cannot.
MatPtr open_mat(const std::string& file, const std::string& unreadable) {
  MatPtr mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY), &Mat_Close);
  if (!mat) throw InputError(unreadable);
  return mat;
}

/// The header of the index-th variable (from 0), read again from the file's start (null when
/// the file has fewer).
VarPtr header_at(mat_t* mat, std::size_t index) {
  Mat_Rewind(mat);
  VarPtr info(nullptr, &Mat_VarFree);
  for (std::size_t i = 0; i <= index; ++i) info.reset(Mat_VarReadNextInfo(mat));
  return info;
}

}  // namespace

std::map<std::string, Eigen::MatrixXd> read_mat_matrices_unchecked(const std::filesystem::path& path,
                                                                   const std::vector<std::string>& required,
                                                                   const std::vector<std::string>& optional) {
  const std::string file = path.string();
  const MatPtr mat = open_mat(file, "MATLAB file '" + file + "' is not a readable .mat file");
  std::vector<std::string> wanted = required;
  wanted.insert(wanted.end(), optional.begin(), optional.end());
  std::map<std::string, Eigen::MatrixXd> out;
  std::string names;
  // Pass 1, headers only: where each wanted variable is (the first of its name counts).
  std::map<std::string, std::size_t> index_of;
  for (std::size_t index = 0;; ++index) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()), &Mat_VarFree);
    if (!info) break;
    const std::string name = info->name ? info->name : "";
    names += (names.empty() ? "" : ", ") + name;
    if (std::find(wanted.begin(), wanted.end(), name) != wanted.end() && !index_of.count(name)) index_of[name] = index;
  }
  // Pass 2, per variable: its header again, then its values into a buffer of its own size.
  for (const auto& [name, index] : index_of) {
    const VarPtr info = header_at(mat.get(), index);
    const std::string where = "MATLAB file '" + file + "', variable '" + name + "'";
    if (!info) throw InputError(where + ": cannot be read again");
    if (info->class_type != MAT_C_DOUBLE || info->isComplex || info->isLogical || info->rank != 2) {
      throw InputError(where + ": expected a real double matrix (save it with double(...))");
    }
    const std::size_t rows = info->dims[0], cols = info->dims[1];
    if (rows > 4096 || cols > 4096) throw InputError(where + ": " + std::to_string(rows) + "x" + std::to_string(cols) + " is too large");
    Eigen::MatrixXd m(static_cast<long>(rows), static_cast<long>(cols));  // column-major, as MATLAB
    if (rows * cols > 0) {
      int start[2] = {0, 0}, stride[2] = {1, 1};
      int edge[2] = {static_cast<int>(rows), static_cast<int>(cols)};
      if (Mat_VarReadData(mat.get(), info.get(), m.data(), start, stride, edge) != 0) {
        throw InputError(where + ": its values cannot be read (truncated or corrupted)");
      }
    }
    out[name] = std::move(m);
  }
  for (const auto& r : required) {
    if (!out.count(r)) {
      throw InputError("MATLAB file '" + file + "': no variable '" + r + "' (variables: " + (names.empty() ? "none" : names) + ")");
    }
  }
  return out;
}

MotionColumns read_motion_mat_unchecked(const std::filesystem::path& path) {
  constexpr std::size_t kMaxMatValues = 200'000'000;
  const std::string file = path.string();
  const MatPtr mat = open_mat(file, "motion file '" + file + "' is not a readable MATLAB .mat file");
  // Pass 1, headers only: the variable to read is the first real double 2×N or N×2 matrix whose
  // name ends in "Accel", else the first such matrix.
  std::size_t chosen_index = 0, index = 0;
  bool found = false, chosen_preferred = false;
  std::string names, chosen_name;
  std::vector<std::string> candidates;  // every real double 2×N or N×2 matrix, in file order
  for (;; ++index) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()), &Mat_VarFree);
    if (!info) break;
    const std::string name = info->name ? info->name : "";
    names += (names.empty() ? "" : ", ") + name;
    const bool two_d = info->rank == 2 && (info->dims[0] == 2 || info->dims[1] == 2) &&
                       info->dims[0] >= 1 && info->dims[1] >= 1 && info->dims[0] * info->dims[1] >= 4;
    // A header may claim any size: refuse more than 2·10^8 values (1.6 GB) before reading it.
    if (two_d && info->dims[0] > 0 && info->dims[1] > kMaxMatValues / info->dims[0]) {
      throw InputError("motion file '" + file + "', variable '" + name + "': " + std::to_string(info->dims[0]) + "×" +
                       std::to_string(info->dims[1]) + " is larger than a ground-motion record can be");
    }
    if (info->class_type != MAT_C_DOUBLE || info->isComplex || info->isLogical || !two_d) continue;
    const bool preferred = name.size() >= 5 && name.compare(name.size() - 5, 5, "Accel") == 0;
    candidates.push_back(name);
    if (!found || (preferred && !chosen_preferred)) {
      chosen_index = index;
      chosen_name = name;
      chosen_preferred = preferred;
      found = true;
    }
  }
  if (!found) {
    throw InputError("motion file '" + file + "': no real double 2×N or N×2 matrix found (variables: " +
                     (names.empty() ? std::string("none") : names) + ")");
  }
  // Pass 2: that variable's header again, then its values into a buffer of its size (not
  // Mat_VarRead by name, which would read the first variable of that name, whatever it is).
  const VarPtr chosen = header_at(mat.get(), chosen_index);
  if (!chosen || chosen->rank != 2) throw InputError("motion file '" + file + "': cannot read its variables again");
  const std::size_t rows = chosen->dims[0];
  const std::size_t cols = chosen->dims[1];
  std::vector<double> values(rows * cols);  // column-major
  int start[2] = {0, 0}, stride[2] = {1, 1};
  int edge[2] = {static_cast<int>(rows), static_cast<int>(cols)};
  if (Mat_VarReadData(mat.get(), chosen.get(), values.data(), start, stride, edge) != 0) {
    throw InputError("motion file '" + file + "', variable '" + chosen->name + "': its values cannot be read "
                     "(truncated or corrupted)");
  }
  const double* data = values.data();
  MotionColumns out;
  if (candidates.size() > 1) {
    std::string others;
    for (const auto& c : candidates) {
      if (c != chosen_name) others += (others.empty() ? "'" : ", '") + c + "'";
    }
    out.notes.push_back("motion file '" + file + "': read variable '" + chosen_name + "'" +
                        (chosen_preferred ? " (its name ends in Accel)" : " (the first)") +
                        "; passed over the other 2-column matrices " + others);
  }
  const bool by_rows = rows == 2;  // 2×N: row 1 time, row 2 acceleration
  const std::size_t n = by_rows ? cols : rows;
  out.time_s.resize(n);
  out.accel_mps2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.time_s[i] = by_rows ? data[2 * i] : data[i];
    out.accel_mps2[i] = by_rows ? data[2 * i + 1] : data[rows + i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(out.time_s[i]) || !std::isfinite(out.accel_mps2[i])) {
      throw InputError("motion file '" + file + "', variable '" + chosen->name + "': sample " +
                       std::to_string(i + 1) + " is not finite");
    }
  }
  return out;
}

}  // namespace rths::formats
