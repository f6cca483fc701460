// The root attributes that say which rths made an analysis file and from which study text: the
// stability and reliability files write them alike (docs/results-format.md).
#pragma once

#include <cstdint>

#include "rths/io/hdf5_file.hpp"
#include "rths/simulation/numerics_version.hpp"

namespace rths::h5 {

/// rths_version, numerics_version, git_commit, created_utc, seconds (attributes) and study_text
/// (a string dataset) of `f`, any file struct with those fields.
template <class File>
void write_provenance(Id root, const File& f) {
  write_attribute(root, "rths_version", f.rths_version);
  write_attribute(root, "numerics_version", static_cast<std::int64_t>(f.numerics_version));
  write_attribute(root, "git_commit", f.git_commit);
  write_attribute(root, "created_utc", f.created_utc);
  write_attribute(root, "seconds", f.seconds);
  write_string(root, "study_text", f.study_text);
}

/// The same fields read back (a file without numerics_version: kUnrecordedNumericsVersion).
template <class File>
void read_provenance(Id root, File& f) {
  f.rths_version = read_string_attribute(root, "rths_version");
  f.numerics_version = read_int_attribute_or(root, "numerics_version", kUnrecordedNumericsVersion);
  f.git_commit = read_string_attribute(root, "git_commit");
  f.created_utc = read_string_attribute(root, "created_utc");
  f.seconds = read_double_attribute(root, "seconds");
  f.study_text = read_string(root, "study_text");
}

}  // namespace rths::h5
