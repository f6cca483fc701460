#include "rths/io/mat_matrices.hpp"

#include "io/formats_module.hpp"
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
  return formats::module().read_mat_matrices(path, required, optional);
}

}  // namespace rths
