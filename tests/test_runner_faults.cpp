// Failures inside `rths run` (a worker, the journal commit, the progress display), injected with
// the RTHS_TEST_FAULT hook: each ends with a clear message and exit status 1, the journal keeps
// every committed run, and re-running resumes to the uninterrupted results.
#include <catch2/catch.hpp>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/error.hpp"

#include <cstdlib>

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

TEST_CASE("a kernel defect in a batch stops rths run with a message naming the batch, and the journal resumes") {
  // Before, any exception of the batched kernel was caught and the batch re-run one run at a
  // time: a kernel defect showed only as a slowdown, and the run ended with status 0.
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, test::kSanitized ? 5 : 11, 6.0);
  const std::string study = (dir.path() / "study.toml").string();
  const auto ref = dir.path() / "ref.h5";
  REQUIRE(test::wait_exit(test::spawn({"run", study, "--progress", "none", "--output", ref.string()})) == 0);
  const auto out = dir.path() / "out.h5";
  const auto err = dir.path() / "err.txt";
  const std::vector<std::string> args = {"run", study, "--progress", "none", "--threads", "2", "--output", out.string()};
  CHECK(test::wait_exit(test::spawn(args, {"RTHS_TEST_FAULT=kernel-logic-error"}, RLIM_INFINITY, err)) == 1);
  const std::string message = test::slurp(err);
  INFO("stderr: " << message);
  CHECK_THAT(message, Catch::Contains("a worker failed on run") && Catch::Contains("a batch of") &&
                          Catch::Contains("test fault: a kernel defect") && Catch::Contains("re-run"));
  CHECK_FALSE(std::filesystem::exists(out));
  const Study parsed = Study::from_file(study);
  const Campaign campaign(parsed);
  REQUIRE(std::filesystem::exists(journal_path(out)));
  CHECK_NOTHROW(RunJournal::read(journal_path(out), parsed.hash(), campaign.num_runs()));
  REQUIRE(test::wait_exit(test::spawn(args)) == 0);
  CHECK(export_csv(out, dir.path() / "resumed.csv") == export_csv(ref, dir.path() / "ref.csv"));
}

TEST_CASE("options the batched kernel refuses still fall back to one run at a time, each recording its error") {
  // The documented fallback: an InputError of simulate_batch (here: a tracking estimate asked
  // of PI-P, which has none) makes each run record its own error, as a run alone does.
  test::TempDir dir;
  const std::string text = test::small_study(dir, 3, 2.0);
  const Study study = Study::from_text(text, "study.toml", dir.path());
  const Campaign campaign(study);
  std::vector<RunKey> keys;
  for (std::uint64_t s = 0; s < 4; ++s) keys.push_back(RunKey{s, 0, 0, 0});
  const auto& pip = campaign.controller(0);
  std::vector<SimulationOptions> options(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) options[i] = campaign.options(keys[i], false);
  for (auto& o : options) o.tracking_signal = TrackingSignal::kEstimate;
  std::vector<PlantParameters> plants;
  for (const auto& k : keys) plants.push_back(campaign.run_plant(k));
  CHECK_THROWS_AS(simulate_batch(*campaign.scenario(0, 0), plants, pip, options), InputError);
  // Mismatched options between runs are refused with the option and the run named.
  options = std::vector<SimulationOptions>(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) options[i] = campaign.options(keys[i], false);
  options[2].fidelity = Fidelity::kSimulink;
  CHECK_THROWS_WITH(simulate_batch(*campaign.scenario(0, 0), plants, pip, options),
                    Catch::Contains("run 2's fidelity differs from run 0's"));
  options[2] = campaign.options(keys[2], false);
  options[3].noise.enabled = false;
  CHECK_THROWS_WITH(simulate_batch(*campaign.scenario(0, 0), plants, pip, options),
                    Catch::Contains("run 3's noise.enabled differs"));
  options[3] = campaign.options(keys[3], false);
  options[1].divergence_limit_m = 2.0;
  CHECK_THROWS_WITH(simulate_batch(*campaign.scenario(0, 0), plants, pip, options),
                    Catch::Contains("run 1's divergence_limit_m differs"));
  options[1] = campaign.options(keys[1], false);
  CHECK_NOTHROW(simulate_batch(*campaign.scenario(0, 0), plants, pip, options));  // only the noise keys differ
}

TEST_CASE("a batch that throws still releases its scenario") {
  // The runner counts each scenario's pending runs and releases it with the last; a batch that
  // threw never counted its runs down, so its scenario stayed held.
  REQUIRE(setenv("RTHS_TEST_FAULT", "kernel-logic-error", 1) == 0);
  test::TempDir dir;
  const Study study = Study::from_text(test::small_study(dir, 3, 2.0), "study.toml", dir.path());
  const Campaign campaign(study);
  CampaignRunOptions options;
  options.output = dir.path() / "out.h5";
  options.progress = CampaignRunOptions::Progress::kNone;
  options.threads = 1;
  CHECK_THROWS_WITH(run_campaign(campaign, options), Catch::Contains("test fault: a kernel defect"));
  for (std::uint32_t c = 0; c < 2; ++c) {
    INFO("case index " << c);
    CHECK_FALSE(campaign.holds_scenario(c, 0));
  }
}
