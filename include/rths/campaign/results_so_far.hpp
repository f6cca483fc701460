// The results of a study as far as it got: complete, still running, or interrupted.
//
// While a study runs (or after it was killed), its results file does not exist yet or holds an
// earlier attempt, and the runs done since are in its journal (`<results>.journal`), whose
// header names the study file and holds its text. read_results_so_far() rebuilds the study
// from that text, takes the runs of the results file (if any) and then those of the journal,
// and returns them with `complete` false while runs are pending: every table then says
// "partial: X of Y runs". It only reads: a running study is not disturbed (a record being
// appended is left out, as a resume would).
#pragma once

#include <filesystem>

#include "rths/io/results_file.hpp"

namespace rths {

/// The results file at `results`, with the runs of its journal when there is one. InputError
/// when neither exists, when the journal's study no longer matches its files (they changed
/// since the run started), or when the files are not rths files.
ResultsFile read_results_so_far(const std::filesystem::path& results);

}  // namespace rths
