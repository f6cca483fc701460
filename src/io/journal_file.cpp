#include "io/journal_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "rths/error.hpp"
#include "util/test_hooks.hpp"

namespace rths::journal {

std::uint32_t crc(const char* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(data), static_cast<uInt>(n)));
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open journal '" + path.string() + "'");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

AppendFile::AppendFile(const std::filesystem::path& path, std::uint64_t good_bytes, const std::string& header)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open journal '" + path.string() + "' for writing: " + std::strerror(errno));
  if (::ftruncate(fd_, static_cast<off_t>(good_bytes)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(good_bytes), SEEK_SET) < 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("cannot prepare journal '" + path.string() + "': " + why);
  }
  if (good_bytes == 0) {
    write_all(header);
    if (::fdatasync(fd_) != 0) {
      ::close(fd_);
      throw std::runtime_error("cannot flush journal '" + path.string() + "'");
    }
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::write_all(const std::string& data) {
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

void AppendFile::append(std::string data, const std::string& hook) {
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

}  // namespace rths::journal
