// The best study of a tuning (`rths tune --best-study`): the study file's text, byte for byte,
// without its [tune] tables, with the tuned entry added; the study `rths run` reads to run the
// tuned controller beside the others.
#pragma once

#include <filesystem>
#include <string>

#include "rths/study/study.hpp"
#include "rths/tune/tune_file.hpp"

namespace rths {

/// The text of a study for `rths run`: `study`'s text without its [tune] tables, its output
/// set to `output`, and the entry "[controllers.<LABEL>-tuned]" (the tuned entry with the best
/// parameters) added after the others. Its runs of the tuned entry are those of the best
/// evaluation, bit for bit: InputError when the tuning is of another numerics version
/// (numerics_version.hpp), whose runs this build cannot reproduce.
std::string best_study_text(const Study& study, const TuneFile& tuning, const std::filesystem::path& output);

/// The first step of best_study_text: a study's TOML text without its [tune] tables (a table runs
/// from its header to the next header at the top level: continuation lines of multi-line arrays,
/// which may start with '[', and multi-line strings are not headers), `output = ...` replaced by
/// `output_line` or, if absent, added before the first table.
std::string study_text_without_tune(const std::string& study_text, const std::string& output_line);

}  // namespace rths
