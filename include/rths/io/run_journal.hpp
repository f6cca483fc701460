// The append-only journal of completed runs that makes campaigns resumable. While a study
// runs, each batch of results is appended and flushed to disk (fdatasync) before it counts as
// committed; after a kill, the next start reads every whole record back and drops a torn tail.
// Header: magic "RTHSJNL6" (runs numbered combination-major, run_index.hpp), study hash (16 hex
// digits), run count u64, numerics version u32 (numerics_version.hpp), then the study file's
// path and text (u32 length + bytes each) and a CRC-32 of the header, so that `rths summary`,
// `export` and `report` can read the results of a study that is still running or was
// interrupted without its study file. Older journals are still read: version 2 (no path and
// text), 3 (records without margins), 4 (no numerics version: numerics version 1) and 5 (records
// without the stability margins, read as NaN); a run
// resumes only from a journal of this build's numerics version, appending in its layout. Record layout (little-endian): run index u64, status u8, force flag
// u8, message length u16, stop time f64, peak force f64, J1..J9 f64, force margin f64, peak
// command f64, command margin f64 (version 4), stability margin f64, delay margin f64 (version 6),
// message bytes, CRC-32 of all of it u32.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rths/simulation/run_record.hpp"

namespace rths {
namespace journal {
class JournalFile;
}

/// One journal record: a run's index (run_index.hpp) and its record. Messages are kept to
/// their first 1000 bytes.
struct JournalRecord {
  std::uint64_t run_index = 0;
  RunRecord run;
};

/// The study a journal belongs to, as its header names it.
struct JournalStudy {
  std::string study_hash;
  std::uint64_t num_runs = 0;
  std::string study_path;  ///< the study file as the run named it (absolute)
  std::string study_text;  ///< its exact text
  std::int64_t numerics_version = 1;  ///< of its records (numerics_version.hpp)
};

class RunJournal {
 public:
  /// Opens `path` for appending, creating it when absent, and holds its lock for the object's
  /// lifetime (io/journal_file.hpp): a second process is refused with InputError naming the
  /// journal and its holder. An existing journal must carry the same study hash and run count
  /// and this build's numerics version, else InputError. Whole records already in it are
  /// returned through `existing`; a torn or corrupted tail is cut off; with `overwrite` it
  /// starts anew. `study_path` and `study_text` go into the header of a new journal.
  RunJournal(const std::filesystem::path& path, const std::string& study_hash, std::uint64_t num_runs,
             std::vector<JournalRecord>& existing, const std::string& study_path = {},
             const std::string& study_text = {}, bool overwrite = false);
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;
  ~RunJournal();

  /// Appends and flushes to disk. Throws std::runtime_error (e.g. disk full) naming the file.
  void append(std::span<const JournalRecord> records);
  const std::filesystem::path& path() const;
  /// Removes the journal from its folder, still locked (the results file holds its runs).
  void remove();

  /// Reads a journal without opening it for writing (header checked as above).
  /// `version` (when given) receives the layout: 2 or 3 (records without margins, read as NaN),
  /// 4 or 5; `numerics_version` the numerics version of the records (of any version: reading is
  /// not resuming).
  static std::vector<JournalRecord> read(const std::filesystem::path& path, const std::string& study_hash,
                                     std::uint64_t num_runs, std::uint64_t* good_bytes = nullptr,
                                     int* version = nullptr, std::int64_t* numerics_version = nullptr);
  /// The study named in a journal's header; nullopt for a version 2 journal or one whose header
  /// is not complete yet. InputError when the file is not a journal.
  static std::optional<JournalStudy> read_study(const std::filesystem::path& path);

 private:
  std::unique_ptr<journal::JournalFile> file_;
  int version_ = 5;  ///< the layout appended records take: that of the journal's existing records
};

}  // namespace rths
