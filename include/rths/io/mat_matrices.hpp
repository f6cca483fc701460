// Named real double matrices from a MATLAB .mat file (v5/v7, as `save('-v7', ...)` writes, or
// v7.3), for controllers designed in MATLAB: e.g. a state-space block's A, B, C, D and ts.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rths {

/// Reads the variables `required` (each must exist) and `optional` (read when present) as real
/// double matrices (a scalar is 1×1). The file passes mat_file::check_mat_file() first.
/// InputError naming the file and variable when the file is missing or unreadable, a required
/// variable is absent, or a variable is not a real double matrix of at most 2 dimensions.
std::map<std::string, Eigen::MatrixXd> read_mat_matrices(const std::filesystem::path& path,
                                                         const std::vector<std::string>& required,
                                                         const std::vector<std::string>& optional = {});

}  // namespace rths
