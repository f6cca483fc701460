// What the append-only journals (run_journal.hpp, tune_journal.hpp) share: little-endian
// field encoding, CRC-32 of a record, and a file that is only ever appended to and flushed to
// disk (fdatasync) before an append counts, after a torn tail was cut off.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

namespace rths::journal {

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <class T>
T get(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

/// CRC-32 (zlib) of n bytes.
std::uint32_t crc(const char* data, std::size_t n);

/// The whole file; InputError "cannot open journal 'PATH'" when it cannot be read.
std::string read_all(const std::filesystem::path& path);

class AppendFile {
 public:
  /// Opens `path` for writing (creating it), keeps its first `good_bytes` bytes and cuts the rest;
  /// with good_bytes = 0 the file starts anew with `header`. Throws std::runtime_error naming it.
  AppendFile(const std::filesystem::path& path, std::uint64_t good_bytes, const std::string& header);
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();

  /// Appends and flushes to disk; throws std::runtime_error (e.g. disk full) naming the file.
  /// Test hooks (util/test_hooks.hpp): holds at "<hook>-K-half" with half of the K-th append
  /// written and at "<hook>-K" once it is on disk.
  void append(std::string data, const std::string& hook);
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_all(const std::string& data);
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t appends_ = 0;
};

}  // namespace rths::journal
