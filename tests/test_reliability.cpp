// Reliability: kill -9 at random moments, corrupted and truncated files, a full disk and a
// read-only output path.
#include <catch2/catch.hpp>
#include <csignal>
#include <fstream>
#include <random>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/campaign/campaign_runner.hpp"

using namespace rths;

namespace {

using test::slurp;
using test::spawn;
using test::wait_exit;

std::string export_csv_of(const std::filesystem::path& results, const std::filesystem::path& csv) {
  REQUIRE(wait_exit(spawn({"export", results.string(), "-o", csv.string()})) == 0);
  return slurp(csv);
}

}  // namespace

TEST_CASE("20 kills aimed by progress, some inside a commit: resume ends with the uninterrupted results") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml")
      << test::small_study(dir, test::kSanitized ? 12 : 40, 8.0, "[histories]\nkeep = \"nominal\"\n");
  const std::string study = (dir.path() / "study.toml").string();
  const auto ref = dir.path() / "ref.h5";
  REQUIRE(wait_exit(spawn({"run", study, "--progress", "none", "--output", ref.string()})) == 0);
  const std::string ref_csv = export_csv_of(ref, dir.path() / "ref.csv");

  const auto out = dir.path() / "killed.h5";
  const auto journal = journal_path(out);
  const auto notify = dir.path() / "held";
  constexpr std::uint64_t kBatchRuns = 3;
  const std::vector<std::string> args = {"run", study, "--progress", "none", "--threads", "2", "--batch-runs",
                                         std::to_string(kBatchRuns), "--output", out.string()};
  const std::string study_hash = Study::from_file(study).hash();
  const Campaign campaign(Study::from_file(study));
  // Where each child is killed is a function of its progress alone: it holds at its K-th commit
  // (half written, or whole while the workers go on simulating), or, once every run is in the
  // journal, with the results file written as a temporary but not yet renamed. The schedule is
  // the test's own, fixed, so that a failure can be replayed.
  std::mt19937 rng(20261213);
  int killed = 0, inside_commit = 0, before_rename = 0;
  for (int i = 0; i < 20; ++i) {
    std::uint64_t done = 0;
    if (std::filesystem::exists(journal)) done = RunJournal::read(journal, study_hash, campaign.num_runs()).size();
    const std::uint64_t remaining = campaign.num_runs() - done;
    // Every commit holds at least one run and at most kBatchRuns, so the process reaches commit K
    // when K <= ceil(remaining / kBatchRuns).
    const std::uint64_t commits_left = (remaining + kBatchRuns - 1) / kBatchRuns;
    std::string point = "results-tmp";
    if (commits_left > 0) {
      const auto k = std::min<std::uint64_t>(commits_left, 1 + rng() % 2);
      point = "commit-" + std::to_string(k) + (rng() % 2 ? "-half" : "");
    }
    std::filesystem::remove(notify);
    const pid_t pid = spawn(args, test::hold_env(point, notify));
    int code = 0;
    const bool held = test::wait_for_hold(pid, notify, &code);
    INFO("kill " << i << " at " << point << ", " << remaining << " runs left; exit code " << code);
    REQUIRE(held);
    kill(pid, SIGKILL);
    REQUIRE(wait_exit(pid) == -SIGKILL);
    ++killed;
    inside_commit += point.ends_with("-half");
    before_rename += point == "results-tmp";
    // After every kill: the journal (if any) reads back, and a results file (if any) is whole.
    if (std::filesystem::exists(journal)) {
      CHECK_NOTHROW(RunJournal::read(journal, study_hash, campaign.num_runs()));
    }
    if (std::filesystem::exists(out)) CHECK_NOTHROW(ResultsFile::read(out));
  }
  INFO("kills: " << killed << ", inside a commit: " << inside_commit << ", before the rename: " << before_rename);
  CHECK(killed == 20);
  CHECK(inside_commit >= 5);
  CHECK(std::filesystem::exists(journal));
  REQUIRE(wait_exit(spawn(args)) == 0);
  CHECK_FALSE(std::filesystem::exists(journal));
  CHECK(export_csv_of(out, dir.path() / "killed.csv") == ref_csv);
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);  // no stale temporaries
  }
}

TEST_CASE("a kill with the results file written but not renamed leaves a temporary that the next run removes") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, 2);
  const std::string study = (dir.path() / "study.toml").string();
  const auto out = dir.path() / "r.h5";
  const auto notify = dir.path() / "held";
  const std::vector<std::string> args = {"run", study, "--progress", "none", "--output", out.string()};
  const pid_t pid = spawn(args, test::hold_env("results-tmp", notify));
  int code = 0;
  REQUIRE(test::wait_for_hold(pid, notify, &code));
  kill(pid, SIGKILL);
  REQUIRE(wait_exit(pid) == -SIGKILL);
  int temporaries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    temporaries += e.path().filename().string().find(".tmp-") != std::string::npos;
  }
  CHECK(temporaries == 1);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(std::filesystem::exists(journal_path(out)));  // every run is still in the journal
  REQUIRE(wait_exit(spawn(args)) == 0);
  CHECK_NOTHROW(ResultsFile::read(out));
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  }
}

TEST_CASE("a corrupted or truncated results file is reported, never read as other numbers") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 3), "small.toml", dir.path()));
  CampaignRunOptions o;
  o.output = dir.path() / "r.h5";
  o.progress = CampaignRunOptions::Progress::kNone;
  run_campaign(campaign, o);
  const std::string original = slurp(o.output);
  const ResultsFile good = ResultsFile::read(o.output);
  std::mt19937 rng(51);
  int reported = 0, unaffected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes = original;
    const bool truncate = trial % 4 == 0;
    if (truncate) {
      bytes.resize(std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng));
    } else {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng);
      bytes[at] = static_cast<char>(bytes[at] ^ (1 << (trial % 8)));
    }
    const auto bad = dir.path() / "bad.h5";
    std::ofstream(bad, std::ios::binary) << bytes;
    try {
      const ResultsFile r = ResultsFile::read(bad);
      // The flipped bit was in unused space: everything must read back unchanged.
      REQUIRE(r.sample_values == good.sample_values);
      for (std::size_t c = 0; c < r.combinations.size(); ++c) {
        REQUIRE(r.combinations[c].status == good.combinations[c].status);
        for (std::size_t i = 0; i < r.combinations[c].criteria.size(); ++i) {
          const double a = r.combinations[c].criteria[i], b = good.combinations[c].criteria[i];
          REQUIRE(((std::isnan(a) && std::isnan(b)) || a == b));
        }
        REQUIRE(r.combinations[c].message == good.combinations[c].message);
      }
      ++unaffected;
    } catch (const InputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains("bad.h5") || Catch::Contains("HDF5"));
      ++reported;
    }
  }
  INFO(reported << " reported, " << unaffected << " unaffected");
  CHECK(reported > 60);
}

TEST_CASE("a full disk gives a clear error and leaves the existing results file intact") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, 3, 6.0, "[histories]\nkeep = \"nominal\"\n");
  const std::string study = (dir.path() / "study.toml").string();
  const auto out = dir.path() / "r.h5";
  REQUIRE(wait_exit(spawn({"run", study, "--progress", "none", "--output", out.string()})) == 0);
  const std::string before = slurp(out);
  REQUIRE(before.size() > 300'000);  // the kept histories make the file large
  // Again, from scratch, with files limited to 200 kB: the journal fits, the results file not.
  const auto err = dir.path() / "err.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{200'000, 200'000};
    setrlimit(RLIMIT_FSIZE, &lim);
    execl(RTHS_EXECUTABLE, RTHS_EXECUTABLE, "run", study.c_str(), "--progress", "none", "--overwrite", "--output",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Exit status 1 with the message: HDF5's clean-up at exit had crashed on the half-closed file
  // (a segmentation fault, status 139, after the message).
  CHECK(wait_exit(pid) == 1);
  CHECK_THAT(slurp(err), Catch::Contains("cannot write results file") && Catch::Contains("r.h5"));
  CHECK(slurp(out) == before);  // untouched
  CHECK_NOTHROW(ResultsFile::read(out));
  const auto no_temporaries = [&] {
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
      CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    }
  };
  no_temporaries();
  CHECK(std::filesystem::exists(journal_path(out)));  // the runs are kept for the next attempt
  // With room again, the same command resumes from the journal and writes the file.
  REQUIRE(wait_exit(spawn({"run", study, "--progress", "none", "--output", out.string()})) == 0);
  CHECK_FALSE(std::filesystem::exists(journal_path(out)));
  CHECK(ResultsFile::read(out).complete);

  // The other commands that write HDF5 files end the same way: rths merge of two shards, and
  // rths export -o (CSV) too, each with status 1, its message and no temporary.
  const auto s0 = dir.path() / "s0.h5", s1 = dir.path() / "s1.h5";
  REQUIRE(wait_exit(spawn({"run", study, "--progress", "none", "--shard", "0/2", "--output", s0.string()})) == 0);
  REQUIRE(wait_exit(spawn({"run", study, "--progress", "none", "--shard", "1/2", "--output", s1.string()})) == 0);
  const auto merged = dir.path() / "merged.h5";
  CHECK(wait_exit(spawn({"merge", merged.string(), s0.string(), s1.string(), "--study", study}, {}, 200'000, err)) == 1);
  CHECK_THAT(slurp(err), Catch::Contains("merged.h5"));
  CHECK_FALSE(std::filesystem::exists(merged));
  const auto csv = dir.path() / "runs.csv";
  CHECK(wait_exit(spawn({"export", out.string(), "-o", csv.string()}, {}, 2'000, err)) == 1);
  CHECK_THAT(slurp(err), Catch::Contains("cannot write export") && Catch::Contains("runs.csv"));
  CHECK_FALSE(std::filesystem::exists(csv));  // no half-written CSV (it had left 2,048 bytes)
  no_temporaries();
}

TEST_CASE("a read-only output path gives a clear error") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, 1);
  const auto err = dir.path() / "err.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    const std::string study = (dir.path() / "study.toml").string();
    execl(RTHS_EXECUTABLE, RTHS_EXECUTABLE, "run", study.c_str(), "--progress", "none", "--output",
          "/proc/rths-results.h5", static_cast<char*>(nullptr));  // /proc refuses new files, even to root
    _exit(127);
  }
  CHECK(wait_exit(pid) != 0);
  CHECK_THAT(slurp(err), Catch::Contains("/proc/rths-results.h5"));
}

TEST_CASE("a journal corrupted in the middle keeps the records before it and redoes the rest") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 5), "small.toml", dir.path()));
  CampaignRunOptions o;
  o.output = dir.path() / "ref.h5";
  o.progress = CampaignRunOptions::Progress::kNone;
  run_campaign(campaign, o);
  o.output = dir.path() / "c.h5";
  o.batch_runs = 1;
  o.stop_after_runs = 12;
  run_campaign(campaign, o);
  const auto j = journal_path(o.output);
  std::string bytes = slurp(j);
  const auto all = RunJournal::read(j, campaign.study().hash(), campaign.num_runs());
  REQUIRE(all.size() >= 12);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(j, std::ios::binary | std::ios::trunc) << bytes;
  const auto kept = RunJournal::read(j, campaign.study().hash(), campaign.num_runs());
  CHECK(kept.size() < all.size());
  for (std::size_t i = 0; i < kept.size(); ++i) CHECK(kept[i].run_index == all[i].run_index);
  o.stop_after_runs = 0;
  CHECK(run_campaign(campaign, o).complete);
  const auto a = ResultsFile::read(dir.path() / "ref.h5"), b = ResultsFile::read(o.output);
  for (std::size_t c = 0; c < a.combinations.size(); ++c) {
    CHECK(a.combinations[c].status == b.combinations[c].status);
    for (std::size_t i = 0; i < a.combinations[c].criteria.size(); ++i) {
      CHECK(a.combinations[c].criteria[i] == b.combinations[c].criteria[i]);
    }
  }
}

TEST_CASE("a journal of rths 0.1 (other run numbering) is refused with a message, not misread") {
  test::TempDir dir;
  const auto j = dir.path() / "old.journal";
  std::string header = "RTHSJNL1";
  header += "0123456789abcdef";
  header += std::string(8, '\0');
  std::ofstream(j, std::ios::binary) << header << std::string(120, 'x');
  CHECK_THROWS_WITH(RunJournal::read(j, "0123456789abcdef", 0),
                    Catch::Contains("old.journal") && Catch::Contains("older rths") && Catch::Contains("--overwrite"));
}
