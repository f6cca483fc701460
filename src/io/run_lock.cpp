#include "rths/io/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rths/error.hpp"

namespace rths {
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

}  // namespace

RunLock::RunLock(const std::filesystem::path& journal) : path_(journal) {
  fd_ = ::open(journal.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open journal '" + journal.string() + "' to lock it: " + std::strerror(errno));
  }
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    const long holder = error == EWOULDBLOCK ? lock_holder(fd_) : 0;
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) {
      throw std::runtime_error("cannot lock journal '" + journal.string() + "': " + std::strerror(error));
    }
    const std::string who = holder > 0 ? "another rths process (pid " + std::to_string(holder) + ")" : "another rths process";
    throw InputError(who + " is running this study into the same results file: it holds the journal '" +
                     journal.string() + "'. Wait for it, or stop it and re-run this command to resume (a killed run "
                     "leaves no stale lock); to run side by side, give each process its own --shard K/N or --output");
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

void RunLock::truncate() {
  if (::ftruncate(fd_, 0) != 0) {
    throw std::runtime_error("cannot empty journal '" + path_.string() + "': " + std::strerror(errno));
  }
}

}  // namespace rths
