// Text files rths writes (CSV exports, report tables, best studies), written whole or not at
// all: to a temporary beside the target, flushed to disk, then renamed over it. A full disk or
// an unwritable folder leaves no half-written file and no temporary.
#pragma once

#include <filesystem>
#include <string>

namespace rths {

/// Writes `text` to `path` atomically. Throws std::runtime_error "cannot write WHAT 'PATH': why"
/// (the old file, if any, untouched).
void write_text_file(const std::filesystem::path& path, const std::string& text, const std::string& what = "file");

}  // namespace rths
