#include "rths/io/mat_matrices.hpp"

#include <matio.h>

#include <algorithm>
#include <memory>

#include "rths/error.hpp"
#include "rths/io/mat_file_check.hpp"

namespace rths {

std::map<std::string, Eigen::MatrixXd> read_mat_matrices(const std::filesystem::path& path,
                                                         const std::vector<std::string>& required,
                                                         const std::vector<std::string>& optional) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError("MATLAB file '" + file + "' does not exist");
  mat_file::check_mat_file(path);
  std::unique_ptr<mat_t, decltype(&Mat_Close)> mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY), &Mat_Close);
  if (!mat) throw InputError("MATLAB file '" + file + "' is not a readable .mat file");
  using VarPtr = std::unique_ptr<matvar_t, decltype(&Mat_VarFree)>;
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
    Mat_Rewind(mat.get());
    VarPtr info(nullptr, &Mat_VarFree);
    for (std::size_t i = 0; i <= index; ++i) info.reset(Mat_VarReadNextInfo(mat.get()));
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

}  // namespace rths
