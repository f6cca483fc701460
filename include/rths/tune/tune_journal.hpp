// The append-only journal of a tuning's evaluations ("<TUNE.h5>.journal") that makes
// `rths tune` resumable: after a kill, the same command replays the optimiser, which asks for
// the same parameter sets in the same order, and every evaluation found in the journal is taken
// from it instead of simulated again. Header: magic "RTHSTUN3", study hash (16 hex digits),
// parameter count u16, constraint count u16, budget u64, numerics version u32
// (numerics_version.hpp; a "RTHSTUN2" journal has none: version 1); a journal of another
// numerics version is refused. Record: index u32, stage u8, feasible
// u8, runs u64, runs not ok u64, objective f64, the parameters f64 × P, the violation f64, the
// constraint values f64 × K, the statistics f64 × 5 × 9 (the recorded
// statistics of stats/statistic.hpp — mean, p50, p95, max, cvar95 — of J1..J9), CRC-32 u32.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rths/tune/tune_file.hpp"

namespace rths {
namespace journal {
class JournalFile;
}

class TuneJournal {
 public:
  /// Opens (creating) `path` and holds its lock for the object's lifetime (io/journal_file.hpp:
  /// a second process is refused with InputError). A journal of another study (or parameter or
  /// constraint count, or budget, or of another rths version) is an InputError. Whole records
  /// already in it are returned through `existing`; a torn tail is cut; with `overwrite` it
  /// starts anew.
  TuneJournal(const std::filesystem::path& path, const std::string& study_hash, std::size_t parameters,
              std::size_t constraints, std::uint64_t budget, std::vector<TuneEvaluation>& existing,
              bool overwrite = false);
  ~TuneJournal();
  /// Appends one evaluation and flushes it to disk (test hook points "tune-commit-K").
  void append(const TuneEvaluation& evaluation);
  /// Removes the journal from its folder, still locked (the tuning file holds its evaluations).
  void remove();

 private:
  std::unique_ptr<journal::JournalFile> file_;
};

}  // namespace rths
