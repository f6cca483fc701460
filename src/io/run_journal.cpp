#include "rths/io/run_journal.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "rths/error.hpp"
#include "util/test_hooks.hpp"

namespace rths {
namespace {

constexpr char kMagic[8] = {'R', 'T', 'H', 'S', 'J', 'N', 'L', '2'};
constexpr char kMagicVersion1[8] = {'R', 'T', 'H', 'S', 'J', 'N', 'L', '1'};
constexpr std::size_t kHeaderBytes = 8 + 16 + 8;  // magic, study hash (hex), runs
constexpr std::size_t kFixedRecordBytes = 8 + 1 + 1 + 2 + 8 + 8 + 8 * kNumCriteria;
constexpr std::size_t kMaxMessage = 1000;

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

std::string header(const std::string& hash, std::uint64_t runs) {
  std::string h(kMagic, 8);
  std::string hex = hash;
  hex.resize(16, '0');
  h += hex;
  put(h, runs);
  return h;
}

std::string encode(const JournalRecord& record) {
  const RunRecord& r = record.run;
  const std::string_view message = std::string_view(r.message).substr(0, kMaxMessage);
  std::string out;
  put(out, record.run_index);
  put(out, static_cast<std::uint8_t>(r.status));
  put(out, static_cast<std::uint8_t>(r.force_saturated ? 1 : 0));
  put(out, static_cast<std::uint16_t>(message.size()));
  put(out, r.stop_time_s);
  put(out, r.peak_force_N);
  for (double j : r.criteria.j) put(out, j);
  out += message;
  const auto crc = static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size())));
  put(out, crc);
  return out;
}

void write_all(int fd, const std::string& data, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write journal '" + path.string() + "': " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::vector<JournalRecord> RunJournal::read(const std::filesystem::path& path, const std::string& study_hash,
                                        std::uint64_t num_runs, std::uint64_t* good_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open journal '" + path.string() + "'");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<JournalRecord> out;
  if (data.size() < kHeaderBytes) {  // killed before the header was complete: empty journal
    if (good_bytes) *good_bytes = 0;
    return out;
  }
  if (data.compare(0, 8, kMagicVersion1, 8) == 0) {
    throw InputError("journal '" + path.string() + "' was written by an older rths that numbered runs otherwise; "
                     "finish it with that version, or use --overwrite to start again");
  }
  if (data.compare(0, kHeaderBytes, header(study_hash, num_runs)) != 0) {
    throw InputError("journal '" + path.string() + "' belongs to another study (or another version of "
                     "this study file); use --overwrite to discard it");
  }
  std::size_t pos = kHeaderBytes;
  while (pos + kFixedRecordBytes + 4 <= data.size()) {
    const char* p = data.data() + pos;
    JournalRecord record;
    RunRecord& r = record.run;
    record.run_index = get<std::uint64_t>(p);
    const auto status = get<std::uint8_t>(p);
    r.force_saturated = get<std::uint8_t>(p) != 0;
    const auto msg_len = get<std::uint16_t>(p);
    if (msg_len > kMaxMessage || pos + kFixedRecordBytes + msg_len + 4 > data.size()) break;
    r.stop_time_s = get<double>(p);
    r.peak_force_N = get<double>(p);
    for (auto& j : r.criteria.j) j = get<double>(p);
    r.message.assign(p, msg_len);
    p += msg_len;
    const auto crc = get<std::uint32_t>(p);
    const std::size_t body = kFixedRecordBytes + msg_len;
    const auto want = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data() + pos), static_cast<uInt>(body)));
    if (crc != want || status > static_cast<std::uint8_t>(RunStatus::kError) || record.run_index >= num_runs) break;
    r.status = static_cast<RunStatus>(status);
    out.push_back(std::move(record));
    pos += body + 4;
  }
  if (good_bytes) *good_bytes = pos;
  return out;
}

RunJournal::RunJournal(const std::filesystem::path& path, const std::string& study_hash,
                       std::uint64_t num_runs, std::vector<JournalRecord>& existing)
    : path_(path) {
  std::error_code ec;
  std::uint64_t good = 0;
  const bool exists = std::filesystem::exists(path, ec);
  if (exists) existing = read(path, study_hash, num_runs, &good);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open journal '" + path.string() + "' for writing: " + std::strerror(errno));
  if (good < kHeaderBytes) {
    good = 0;
    existing.clear();
  }
  if (::ftruncate(fd_, static_cast<off_t>(good)) != 0 || ::lseek(fd_, static_cast<off_t>(good), SEEK_SET) < 0) {
    throw std::runtime_error("cannot prepare journal '" + path.string() + "': " + std::strerror(errno));
  }
  if (good == 0) {
    write_all(fd_, header(study_hash, num_runs), path_);
    if (::fdatasync(fd_) != 0) throw std::runtime_error("cannot flush journal '" + path.string() + "'");
  }
}

RunJournal::~RunJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RunJournal::append(std::span<const JournalRecord> records) {
  std::string data;
  for (const auto& r : records) data += encode(r);
  ++commits_;
  // Test hooks: hold with half of this commit written, or once it is on disk (util/test_hooks.hpp).
  const bool hooks = test_hooks::active();
  if (hooks && data.size() > 1) {
    const std::string point = "commit-" + std::to_string(commits_) + "-half";
    write_all(fd_, data.substr(0, data.size() / 2), path_);
    test_hooks::hold_point(point);
    data = data.substr(data.size() / 2);
  }
  write_all(fd_, data, path_);
  if (::fdatasync(fd_) != 0) {
    throw std::runtime_error("cannot flush journal '" + path_.string() + "': " + std::strerror(errno));
  }
  if (hooks) test_hooks::hold_point("commit-" + std::to_string(commits_));
}

}  // namespace rths
