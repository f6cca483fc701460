// Failures inside `rths run` (a worker, the journal commit, the progress display), injected with
// the RTHS_TEST_FAULT hook: each ends with a clear message and exit status 1, the journal keeps
// every committed run, and re-running resumes to the uninterrupted results.
#include <catch2/catch.hpp>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/study/campaign_runner.hpp"

using namespace rths;

namespace {

std::string export_csv(const std::filesystem::path& results, const std::filesystem::path& csv) {
  REQUIRE(test::wait_exit(test::spawn({"export", results.string(), "-o", csv.string()})) == 0);
  return test::slurp(csv);
}

struct Fault {
  const char* point;
  const char* message;  ///< what the error must say besides the point
};

}  // namespace

TEST_CASE("a failure in a worker, a commit or the progress display ends clearly and keeps the journal") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, test::kSanitized ? 5 : 11, 6.0);
  const std::string study = (dir.path() / "study.toml").string();
  const auto ref = dir.path() / "ref.h5";
  REQUIRE(test::wait_exit(test::spawn({"run", study, "--progress", "none", "--output", ref.string()})) == 0);
  const std::string ref_csv = export_csv(ref, dir.path() / "ref.csv");
  const Study parsed = Study::from_file(study);
  const Campaign campaign(parsed);

  const Fault faults[] = {{"worker-run-13", "a worker failed on run"},
                          {"commit", "test fault at commit"},
                          {"progress", "test fault at progress"}};
  for (const auto& fault : faults) {
    INFO("fault at " << fault.point);
    const auto out = dir.path() / (std::string(fault.point) + ".h5");
    const auto err = dir.path() / "err.txt";
    const std::vector<std::string> args = {"run", study, "--progress", "log", "--threads", "2", "--batch-runs", "4",
                                           "--output", out.string()};
    const pid_t pid = test::spawn(args, {std::string("RTHS_TEST_FAULT=") + fault.point}, RLIM_INFINITY, err);
    CHECK(test::wait_exit(pid) == 1);
    const std::string message = test::slurp(err);
    INFO("stderr: " << message);
    CHECK_THAT(message, Catch::Contains("rths: error:") && Catch::Contains(std::string("test fault at ") + fault.point) &&
                            Catch::Contains(fault.message) && Catch::Contains("re-run"));
    CHECK_FALSE(std::filesystem::exists(out));  // no results file from a failed run
    REQUIRE(std::filesystem::exists(journal_path(out)));
    const auto kept = RunJournal::read(journal_path(out), parsed.hash(), campaign.num_runs());
    // The batches started before the fault finish and are committed: of the 12 runs started before
    // it, at most 7 share the failing batch.
    if (std::string(fault.point) == "worker-run-13") CHECK(kept.size() >= 5);
    // Without the fault, the same command resumes and ends with the uninterrupted results.
    REQUIRE(test::wait_exit(test::spawn(args)) == 0);
    CHECK(export_csv(out, dir.path() / "resumed.csv") == ref_csv);
  }
}
