// The one journal layer under the run, tuning and reliability journals (run_journal.hpp,
// tune_journal.hpp, reliability_study.cpp): the magic that names a journal's kind and layout
// version, little-endian fields, records sealed by a CRC-32, and the file itself — locked by
// one process from before it is read until that process ends, appended to with O_APPEND, and
// flushed to disk (fdatasync) before an append counts.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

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

/// The whole file, for a reader that takes no lock (`rths summary` of a run in progress);
/// InputError "cannot open journal 'PATH'" when it cannot be read.
std::string read_all(const std::filesystem::path& path);

/// A journal's first 8 bytes: "RTHS", its kind ("JNL" runs, "TUN" tuning, "REL" reliability)
/// and its layout version, one digit.
std::string magic(std::string_view kind, int version);
/// The layout version of a journal of `kind` whose bytes are `data`; nullopt when `data` does not
/// start with that kind's magic (another kind, not a journal, or fewer than 8 bytes).
std::optional<int> layout_version(const std::string& data, std::string_view kind);

/// Appends the CRC-32 of `record` to it: the last field of every record.
void seal(std::string& record);
/// True when the `bytes` bytes at data[pos] (a record with its seal) end with the CRC-32 of the
/// others; false when they run past the end of `data`.
bool sealed(const std::string& data, std::size_t pos, std::size_t bytes);

/// What a journal's lock protects, for the message a second process gets.
struct LockedOutput {
  std::string file = "results file";                       ///< "results file", "tuning file", ...
  std::string side_by_side = "--shard K/N or --output";    ///< how two processes may run at once
};

/// A journal file held by this process. The constructor opens it (creating it empty), takes
/// its advisory lock (flock: the kernel releases it however the process ends, so kill -9 leaves
/// no stale lock) and checks that the locked file is still the one at the path — a process that
/// finished may have removed it meanwhile; then the new file at the path is opened and locked.
/// Only then are its bytes read. A second process is refused with InputError naming the journal
/// and, when /proc/locks tells, the pid that holds it.
class JournalFile {
 public:
  JournalFile(const std::filesystem::path& path, const LockedOutput& output = {});
  JournalFile(const JournalFile&) = delete;
  JournalFile& operator=(const JournalFile&) = delete;
  ~JournalFile();  // closing releases the lock

  /// The bytes the journal had once locked.
  const std::string& contents() const { return contents_; }
  /// Keeps the first `good_bytes` bytes (cuts a torn or corrupted tail); with good_bytes = 0 the
  /// file starts anew with `header`, flushed to disk. Throws std::runtime_error naming the file.
  void start(std::uint64_t good_bytes, const std::string& header);
  /// Appends (O_APPEND) and flushes to disk; throws std::runtime_error (e.g. disk full) naming the
  /// file. Test hooks (util/test_hooks.hpp): holds at "<hook>-K-half" with half of the K-th append
  /// written and at "<hook>-K" once it is on disk.
  void append(std::string data, const std::string& hook);
  /// Removes the journal from its folder, still locked (its work is in the output file now).
  void remove();
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_all(const std::string& data);
  std::filesystem::path path_;
  int fd_ = -1;
  std::string contents_;
  std::uint64_t appends_ = 0;
};

}  // namespace rths::journal
