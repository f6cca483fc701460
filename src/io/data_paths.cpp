#include "rths/io/data_paths.hpp"

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "rths/error.hpp"

namespace rths {
namespace {

bool holds_data(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "benchmark" / "cases.json", ec);
}

std::filesystem::path executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : exe.parent_path();
}

}  // namespace

std::filesystem::path data_directory() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("RTHS_DATA_DIR"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  if (const auto exe_dir = executable_directory(); !exe_dir.empty()) {
    candidates.push_back(exe_dir / ".." / "share" / "rths" / "data");
  }
#ifdef RTHS_SOURCE_DATA_DIR
  candidates.emplace_back(RTHS_SOURCE_DATA_DIR);
#endif
  for (const auto& dir : candidates) {
    if (holds_data(dir)) return std::filesystem::weakly_canonical(dir);
  }
  std::string looked;
  for (const auto& dir : candidates) looked += "\n  " + dir.string();
  throw InputError("cannot find rths's benchmark data (benchmark/cases.json); looked in:" + looked +
                   "\nset RTHS_DATA_DIR to the folder holding benchmark/");
}

}  // namespace rths
