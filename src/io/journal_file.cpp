#include "io/journal_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rths/error.hpp"
#include "util/test_hooks.hpp"

namespace rths::journal {
namespace {

/// The pid that holds a FLOCK on the file of `fd`, from /proc/locks ("1: FLOCK ADVISORY WRITE
/// 1234 08:01:5678 0 EOF"); 0 when not found.
long lock_holder(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return 0;
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream in(line);
    std::string number, kind, mode, access, device;
    long pid = 0;
    if (!(in >> number >> kind)) continue;
    if (kind == "->") in >> kind;  // a waiter: "1: -> FLOCK ..."
    if (!(in >> mode >> access >> pid >> device) || kind != "FLOCK") continue;
    unsigned major = 0, minor = 0;
    unsigned long long inode = 0;
    if (std::sscanf(device.c_str(), "%x:%x:%llu", &major, &minor, &inode) != 3) continue;
    if (inode == st.st_ino && major == ::major(st.st_dev) && minor == ::minor(st.st_dev)) return pid;
  }
  return 0;
}

/// True when `fd` is the file now at `path` (same device and inode).
bool is_file_at(int fd, const std::filesystem::path& path) {
  struct stat held {}, at_path {};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &at_path) == 0 && held.st_dev == at_path.st_dev &&
         held.st_ino == at_path.st_ino;
}

std::string read_fd(int fd, const std::filesystem::path& path) {
  std::string out;
  char buffer[1 << 16];
  for (off_t offset = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot read journal '" + path.string() + "': " + std::strerror(errno));
    }
    if (n == 0) return out;
    out.append(buffer, static_cast<std::size_t>(n));
    offset += n;
  }
}

}  // namespace

std::uint32_t crc(const char* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(data), static_cast<uInt>(n)));
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open journal '" + path.string() + "'");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string magic(std::string_view kind, int version) { return "RTHS" + std::string(kind) + std::to_string(version); }

std::optional<int> layout_version(const std::string& data, std::string_view kind) {
  const std::string start = "RTHS" + std::string(kind);
  if (data.size() < 8 || data.compare(0, start.size(), start) != 0) return std::nullopt;
  const char digit = data[start.size()];
  if (digit < '0' || digit > '9') return std::nullopt;
  return digit - '0';
}

void seal(std::string& record) { put(record, crc(record.data(), record.size())); }

bool sealed(const std::string& data, std::size_t pos, std::size_t bytes) {
  if (bytes < 4 || pos + bytes > data.size()) return false;
  const char* at = data.data() + pos + bytes - 4;
  return get<std::uint32_t>(at) == crc(data.data() + pos, bytes - 4);
}

JournalFile::JournalFile(const std::filesystem::path& path, const LockedOutput& output) : path_(path) {
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error("cannot open journal '" + path.string() + "' for writing: " + std::strerror(errno));
    }
    int locked = -1;
    while ((locked = ::flock(fd_, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
    }
    if (locked != 0) {
      const int error = errno;
      const long holder = error == EWOULDBLOCK ? lock_holder(fd_) : 0;
      ::close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK) {
        throw std::runtime_error("cannot lock journal '" + path.string() + "': " + std::strerror(error));
      }
      const std::string who =
          holder > 0 ? "another rths process (pid " + std::to_string(holder) + ")" : "another rths process";
      throw InputError(who + " is running this study into the same " + output.file + ": it holds the journal '" +
                       path.string() + "'. Wait for it, or stop it and re-run this command to resume (a killed run " +
                       "leaves no stale lock); to run side by side, give each process its own " + output.side_by_side);
    }
    if (is_file_at(fd_, path)) break;
    // The holder finished and removed it between our open and our lock: lock the one there now.
    ::close(fd_);
    fd_ = -1;
    if (attempt == 100) throw std::runtime_error("cannot lock journal '" + path.string() + "': it keeps being replaced");
  }
  try {
    contents_ = read_fd(fd_, path);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

JournalFile::~JournalFile() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalFile::start(std::uint64_t good_bytes, const std::string& header) {
  if (::ftruncate(fd_, static_cast<off_t>(good_bytes)) != 0) {
    throw std::runtime_error("cannot prepare journal '" + path_.string() + "': " + std::strerror(errno));
  }
  contents_.resize(std::min<std::size_t>(contents_.size(), good_bytes));
  if (good_bytes == 0) {
    write_all(header);
    if (::fdatasync(fd_) != 0) {
      throw std::runtime_error("cannot flush journal '" + path_.string() + "': " + std::strerror(errno));
    }
  }
}

void JournalFile::write_all(const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write journal '" + path_.string() + "': " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

void JournalFile::append(std::string data, const std::string& hook) {
  ++appends_;
  const bool hooks = test_hooks::active();
  if (hooks && data.size() > 1) {
    write_all(data.substr(0, data.size() / 2));
    test_hooks::hold_point(hook + "-" + std::to_string(appends_) + "-half");
    data = data.substr(data.size() / 2);
  }
  write_all(data);
  if (::fdatasync(fd_) != 0) {
    throw std::runtime_error("cannot flush journal '" + path_.string() + "': " + std::strerror(errno));
  }
  if (hooks) test_hooks::hold_point(hook + "-" + std::to_string(appends_));
}

void JournalFile::remove() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace rths::journal
