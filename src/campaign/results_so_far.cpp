#include "rths/campaign/results_so_far.hpp"

#include "rths/error.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/study/study.hpp"

namespace rths {

ResultsFile read_results_so_far(const std::filesystem::path& results) {
  const std::filesystem::path journal = journal_path(results);
  std::error_code ec;
  const bool has_results = std::filesystem::exists(results, ec);
  if (!std::filesystem::exists(journal, ec)) {
    if (!has_results) throw InputError("no results file '" + results.string() + "' (and no journal of a study running into it)");
    return ResultsFile::read(results);
  }
  const auto header = RunJournal::read_study(journal);
  if (!header) {  // a journal of an older rths, or one whose header is still being written
    if (has_results) return ResultsFile::read(results);
    throw InputError("no results file '" + results.string() + "' yet, and its journal '" + journal.string() +
                     "' does not name its study (written by an older rths, or the study is starting)");
  }
  const std::filesystem::path study_path(header->study_path);
  Study study = Study::from_text(header->study_text, header->study_path.empty() ? journal.string() : header->study_path,
                                 study_path.parent_path());
  study.path = study_path;
  if (study.hash().substr(0, 16) != header->study_hash.substr(0, 16)) {
    throw InputError("journal '" + journal.string() + "': the study '" + study.name + "' or a file it names (" +
                     header->study_path + ") changed since the run started; its runs cannot be read against it");
  }
  const Campaign campaign(std::move(study));
  ResultsFile so_far = results_skeleton(campaign);
  const RunIndex& runs = campaign.runs();
  if (has_results) {
    const ResultsFile previous = ResultsFile::read(results);
    if (previous.study_hash == so_far.study_hash && previous.num_samples == so_far.num_samples) {
      so_far.started_at = previous.started_at;
      so_far.shard_index = previous.shard_index;
      so_far.shard_count = previous.shard_count;
      for (std::size_t c = 0; c < previous.combinations.size(); ++c) {
        for (std::uint64_t i = 0; i < previous.num_samples; ++i) {
          if (previous.has_run(c, i)) so_far.store(c, i, previous.record(c, i));
        }
      }
    }
  }
  for (const auto& r : RunJournal::read(journal, header->study_hash, header->num_runs)) {
    if (r.run_index < runs.num_runs()) so_far.store(runs.combination_of(r.run_index), runs.sample_of(r.run_index), r.run);
  }
  so_far.complete = so_far.runs_done() == runs.num_runs();
  return so_far;
}

}  // namespace rths
