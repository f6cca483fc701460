#include "rths/io/data_paths.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "rths/error.hpp"

// The source tree's folders, the last place looked (CMake defines them for librths).
#ifndef RTHS_SOURCE_DATA_DIR
#define RTHS_SOURCE_DATA_DIR nullptr
#endif
#ifndef RTHS_SOURCE_ANALYSIS_DIR
#define RTHS_SOURCE_ANALYSIS_DIR nullptr
#endif

namespace rths {
namespace {

std::filesystem::path executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : exe.parent_path();
}

/// The first of: $env, <exe>/../share/rths/<sub>, <librths>/../share/rths/<sub>, `source`, that
/// holds `marker`; InputError listing them otherwise.
std::filesystem::path find_shipped(const char* env, const char* sub, const std::filesystem::path& marker,
                                   const char* source, const std::string& what) {
  std::vector<std::filesystem::path> candidates;
  if (const char* e = std::getenv(env); e != nullptr && *e != '\0') candidates.emplace_back(e);
  for (const auto& dir : {executable_directory(), library_directory()}) {
    if (!dir.empty()) candidates.push_back(dir / ".." / "share" / "rths" / sub);
  }
  if (source != nullptr) candidates.emplace_back(source);
  std::error_code ec;
  for (const auto& dir : candidates) {
    if (std::filesystem::is_regular_file(dir / marker, ec)) return std::filesystem::weakly_canonical(dir);
  }
  std::string looked;
  for (const auto& dir : candidates) looked += "\n  " + dir.string();
  throw InputError("cannot find " + what + " (" + marker.string() + "); looked in:" + looked + "\nset " + env +
                   " to the folder that holds it");
}

}  // namespace

std::filesystem::path library_directory() {
  static const char anchor = 0;  // an address inside librths.so
  Dl_info info{};
  if (dladdr(&anchor, &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const auto path = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::filesystem::path(info.dli_fname).parent_path() : path.parent_path();
}

std::filesystem::path data_directory() {
  return find_shipped("RTHS_DATA_DIR", "data", std::filesystem::path("benchmark") / "cases.json",
                      RTHS_SOURCE_DATA_DIR, "rths's benchmark data");
}

std::filesystem::path analysis_directory() {
  return find_shipped("RTHS_ANALYSIS_DIR", "analysis", "plot_distributions.py", RTHS_SOURCE_ANALYSIS_DIR,
                      "rths's analysis scripts");
}

}  // namespace rths
