// Helpers for the fuzz targets: hand libFuzzer's bytes to readers that take a file path,
// without touching the disk (an anonymous memory file).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace rths::fuzz {

/// An anonymous in-memory file holding the input; path() names it for the readers.
class MemoryFile {
 public:
  MemoryFile(const std::uint8_t* data, std::size_t size, const char* suffix) : suffix_(suffix) {
    fd_ = memfd_create("rths-fuzz", 0);
    std::size_t done = 0;
    while (fd_ >= 0 && done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
  }
  ~MemoryFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  bool ok() const { return fd_ >= 0; }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_ = -1;
  const char* suffix_;
};

}  // namespace rths::fuzz
