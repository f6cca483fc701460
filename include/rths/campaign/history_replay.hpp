// The time histories a study keeps ([histories] in docs/study-format.md): which runs (the nominal
// sample of every combination, or the worst by a criterion), replayed from their keys once every
// run's results are known — a run is a pure function of its key, so its replay is the run —
// while the results file writes the previous one.
#pragma once

#include "rths/campaign/campaign.hpp"
#include "rths/io/results_file.hpp"

namespace rths {

/// The time histories the study asks to keep (needs every run's results), at most
/// histories.max_total, each replayed when the results file asks for it. Empty for keep = none.
/// `campaign` must outlive the source. InputError when `results` are of another numerics version
/// (numerics_version.hpp): the replays would not be their runs.
ResultsFile::HistorySource history_source(const Campaign& campaign, const ResultsFile& results);

}  // namespace rths
