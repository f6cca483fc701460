// The append-only journal of completed runs that makes campaigns resumable. While a study
// runs, each batch of results is appended and flushed to disk (fdatasync) before it counts as
// committed; after a kill, the next start reads every whole record back and drops a torn tail.
// Header: magic "RTHSJNL2" (version 2: runs numbered combination-major, run_index.hpp), study
// hash (16 hex digits), run count u64. Record layout (little-endian): run index u64, status u8,
// force flag u8, message length u16, stop time f64, peak force f64, J1..J9 f64, message bytes,
// CRC-32 of all of it u32.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rths/simulation/run_record.hpp"

namespace rths {
namespace journal {
class AppendFile;
}

/// One journal record: a run's index (run_index.hpp) and its record. Messages are kept to
/// their first 1000 bytes.
struct JournalRecord {
  std::uint64_t run_index = 0;
  RunRecord run;
};

class RunJournal {
 public:
  /// Opens `path` for appending, creating it when absent. An existing journal must carry the
  /// same study hash and run count, else InputError. Whole records already in it are returned
  /// through `existing`; a torn or corrupted tail is cut off.
  RunJournal(const std::filesystem::path& path, const std::string& study_hash, std::uint64_t num_runs,
             std::vector<JournalRecord>& existing);
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;
  ~RunJournal();

  /// Appends and flushes to disk. Throws std::runtime_error (e.g. disk full) naming the file.
  void append(std::span<const JournalRecord> records);
  const std::filesystem::path& path() const;

  /// Reads a journal without opening it for writing (header checked as above).
  static std::vector<JournalRecord> read(const std::filesystem::path& path, const std::string& study_hash,
                                     std::uint64_t num_runs, std::uint64_t* good_bytes = nullptr);

 private:
  std::unique_ptr<journal::AppendFile> file_;
};

}  // namespace rths
