// The numerics version: which arithmetic a run's bits come from (docs/model.md §12).
//
// Within one numerics version a run's J1–J9 and every stored value are bitwise the same alone or
// in any batch, lane, thread count, shard, MPI rank or instruction set. A new version of rths
// may change them (a cheaper formula, another noise generator); it then raises
// kNumericsVersion, and every file that holds computed values records the version that computed
// them: results, history, tuning and reliability files (root attribute `numerics_version`) and
// the run, tuning and reliability journals (their headers). Resuming, merging, replaying a run
// and writing a tuning's best study refuse to combine values of another version with new ones
// (require_numerics_version); reading, summarising, exporting and reporting a file of any
// version works as before.
#pragma once

#include <cstdint>
#include <string>

namespace rths {

/// The numerics version of this build. History (docs/model.md §12):
///   1  rths 0.1 – 0.3.0-dev: files without a `numerics_version` attribute.
///   2  SMC's command filter multiplies by 1/d, e/(d·a) and (1 − e/d)/a, computed once, instead
///      of dividing by d and a at every RK4 stage.
///   3  Sensor noise from Philox 4×32 (two ticks per counter, 32-bit uniforms) instead of
///      Philox 2×64 (docs/model.md §10).
///   4  J1–J9 block by block as a run goes (docs/model.md §7): J2–J9's sums of squares about
///      each 256-tick block's mean, merged pairwise, instead of about the whole run's mean
///      after it; J1's signals centred on their first block's means instead of the whole run's.
inline constexpr std::int64_t kNumericsVersion = 4;

/// The version of a file or journal that records none: written before versions were recorded.
inline constexpr std::int64_t kUnrecordedNumericsVersion = 1;

/// Throws InputError unless `found` is kNumericsVersion:
///   "<what> holds values of numerics version <found> (rths <written_by>), but this rths <kVersion>
///    computes numerics version <kNumericsVersion> (docs/model.md §12); <remedy>"
/// `written_by` may be empty (journals record no rths version).
void require_numerics_version(std::int64_t found, const std::string& written_by, const std::string& what,
                              const std::string& remedy);

}  // namespace rths
