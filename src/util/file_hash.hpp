// The hash of a file's bytes: what the engine cache (api/engine.cpp) and the plug-in loader
// compare to see that a file changed since it was read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rths/stats/counter_random.hpp"

namespace rths {

/// stable_hash (FNV-1a 64) of the file's bytes; 0 when it cannot be read.
inline std::uint64_t file_content_hash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return stable_hash(bytes.str());
}

}  // namespace rths
