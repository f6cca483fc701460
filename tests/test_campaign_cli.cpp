// Campaigns through the rths executable: a real SIGKILL, then resume.
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/results_so_far.hpp"

namespace {

using rths::test::run_cli;

/// Kills a held child when the test ends, however it ends.
struct KillAtExit {
  pid_t pid;
  ~KillAtExit() {
    if (pid > 0 && kill(pid, SIGKILL) == 0) rths::test::wait_exit(pid);
  }
};

using rths::test::slurp;

/// Runs `study` uninterrupted into dir/ref.h5 and exports it to dir/ref.csv, the reference of
/// the interrupted runs.
void write_reference_csv(const rths::test::TempDir& dir, const std::string& study) {
  REQUIRE(run_cli("run " + study + " --threads 2 --progress none --output " + (dir.path() / "ref.h5").string()) == 0);
  REQUIRE(run_cli("export " + (dir.path() / "ref.h5").string() + " -o " + (dir.path() / "ref.csv").string()) == 0);
}

}  // namespace

TEST_CASE("kill -9 during a campaign loses nothing committed, and re-running resumes to identical results") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 15, 8.0);
  const std::string study = (dir.path() / "study.toml").string();
  write_reference_csv(dir, study);

  const auto out = dir.path() / "killed.h5";
  const auto journal = dir.path() / "killed.h5.journal";
  // Kill once a batch is committed: the child holds right after its first commit.
  const auto notify = dir.path() / "held";
  const pid_t child = rths::test::spawn({"run", study, "--threads", "2", "--progress", "none", "--batch-runs", "8",
                                         "--output", out.string()},
                                        rths::test::hold_env("commit-1", notify));
  int code = 0;
  REQUIRE(rths::test::wait_for_hold(child, notify, &code));
  kill(child, SIGKILL);
  CHECK(rths::test::wait_exit(child) == -SIGKILL);
  CHECK_FALSE(std::filesystem::exists(out));  // the results file appears only when written whole
  CHECK(std::filesystem::exists(journal));

  REQUIRE(run_cli("run " + study + " --threads 2 --progress none --output " + out.string()) == 0);
  CHECK_FALSE(std::filesystem::exists(journal));
  REQUIRE(run_cli("export " + out.string() + " -o " + (dir.path() / "resumed.csv").string()) == 0);
  CHECK(slurp(dir.path() / "resumed.csv") == slurp(dir.path() / "ref.csv"));
}

TEST_CASE("SIGINT and SIGTERM stop rths run after the commit in progress, say what is committed, and it resumes") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 15, 8.0);
  const std::string study = (dir.path() / "study.toml").string();
  write_reference_csv(dir, study);
  for (const int signal : {SIGINT, SIGTERM}) {
    INFO("signal " << signal);
    const auto out = dir.path() / fmt::format("sig{}.h5", signal);
    const auto notify = dir.path() / fmt::format("held{}", signal);
    const auto err = dir.path() / "err.txt";
    const std::vector<std::string> args = {"run", study, "--threads", "2", "--progress", "none", "--batch-runs", "8",
                                           "--output", out.string()};
    // The signal arrives while the second commit is on disk and the workers go on.
    const pid_t child = rths::test::spawn(args, rths::test::hold_env("commit-2", notify), RLIM_INFINITY, err);
    KillAtExit guard{child};
    int code = 0;
    REQUIRE(rths::test::wait_for_hold(child, notify, &code));
    kill(child, signal);
    CHECK(rths::test::wait_exit(child) == 128 + signal);
    guard.pid = 0;
    const std::string message = slurp(err);
    INFO("stderr: " << message);
    CHECK_THAT(message, Catch::Contains(signal == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM") &&
                            Catch::Contains("runs are committed in") && Catch::Contains("run the same command to resume"));
    CHECK_FALSE(std::filesystem::exists(out));
    REQUIRE(std::filesystem::exists(rths::journal_path(out)));
    const rths::Study parsed = rths::Study::from_file(study);
    const rths::Campaign campaign(parsed);
    const auto kept = rths::RunJournal::read(rths::journal_path(out), parsed.hash(), campaign.num_runs());
    CHECK(kept.size() >= 16);  // the two commits of 8 before the signal, and whatever came after
    // The message's count is the journal's.
    CHECK_THAT(message, Catch::Contains(fmt::format("{} of {} runs are committed", kept.size(), campaign.num_runs())));
    REQUIRE(rths::test::wait_exit(rths::test::spawn(args)) == 0);
    REQUIRE(run_cli("export " + out.string() + " -o " + (dir.path() / "resumed.csv").string()) == 0);
    CHECK(slurp(dir.path() / "resumed.csv") == slurp(dir.path() / "ref.csv"));
  }
}

TEST_CASE("a second rths run of a running study is refused, naming the first, and after a kill -9 of the first it resumes") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 15, 8.0);
  const std::string study = (dir.path() / "study.toml").string();
  write_reference_csv(dir, study);
  const auto out = dir.path() / "twice.h5";
  const auto notify = dir.path() / "held";
  const std::vector<std::string> args = {"run", study, "--threads", "2", "--progress", "none", "--batch-runs", "8",
                                         "--output", out.string()};
  const pid_t first = rths::test::spawn(args, rths::test::hold_env("commit-1", notify));
  KillAtExit guard{first};
  int code = 0;
  REQUIRE(rths::test::wait_for_hold(first, notify, &code));
  const auto journal_before = slurp(rths::journal_path(out));
  const auto err = dir.path() / "err.txt";
  CHECK(rths::test::wait_exit(rths::test::spawn(args, {}, RLIM_INFINITY, err)) == 2);
  const std::string message = slurp(err);
  INFO("stderr: " << message);
  CHECK_THAT(message, Catch::Contains(fmt::format("another rths process (pid {})", first)) &&
                          Catch::Contains("is running this study") && Catch::Contains("--shard"));
  CHECK(slurp(rths::journal_path(out)) == journal_before);  // the second touched nothing
  // A shard of its own runs beside it.
  CHECK(rths::test::wait_exit(rths::test::spawn({"run", study, "--progress", "none", "--shard", "0/2", "--output",
                                                 rths::shard_path(out, 0, 2).string()})) == 0);
  kill(first, SIGKILL);
  CHECK(rths::test::wait_exit(first) == -SIGKILL);
  guard.pid = 0;
  // The kernel released the lock with the process: the same command resumes.
  REQUIRE(rths::test::wait_exit(rths::test::spawn(args)) == 0);
  REQUIRE(run_cli("export " + out.string() + " -o " + (dir.path() / "twice.csv").string()) == 0);
  CHECK(slurp(dir.path() / "twice.csv") == slurp(dir.path() / "ref.csv"));
}

TEST_CASE("rths simulate --study replays a campaign run exactly") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 3);
  const std::string study = (dir.path() / "study.toml").string();
  REQUIRE(run_cli("run " + study + " --progress none --output " + (dir.path() / "r.h5").string()) == 0);
  REQUIRE(run_cli("export " + (dir.path() / "r.h5").string() + " -o " + (dir.path() / "r.csv").string()) == 0);
  const std::string cmd = std::string(RTHS_EXECUTABLE) + " simulate --study " + study +
                          " --sample 2 --controller SMC --case 3 --motion quake --format json > " +
                          (dir.path() / "one.json").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string json = slurp(dir.path() / "one.json");
  const std::string csv = slurp(dir.path() / "r.csv");
  const auto row_start = csv.find("\n2,SMC,3,quake,");
  REQUIRE(row_start != std::string::npos);
  std::string row = csv.substr(row_start + 1, csv.find('\n', row_start + 1) - row_start - 1);
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  REQUIRE(cells.size() == 26);  // ..., J9, status, force_margin, peak_command, command_margin, stability_margin,
                                // delay_margin_ms, margin_basis, delay_tolerance_ms, delay_tolerance_capped
  for (int j = 0; j < 9; ++j) {
    // The JSON holds the same double (printed with round-trip precision).
    const std::string key = "\"J" + std::to_string(j + 1) + "\": ";
    const auto p = json.find(key);
    REQUIRE(p != std::string::npos);
    const double from_json = std::stod(json.substr(p + key.size()));
    CHECK(from_json == std::stod(cells[8 + static_cast<std::size_t>(j)]));
  }
  CHECK(run_cli("simulate --study " + study + " --sample 99 --controller SMC --case 3 --motion quake") == 2);
  CHECK(run_cli("simulate --study " + study + " --controller LQR --case 3 --motion quake") == 2);
}

TEST_CASE("summary and export reject files that are not rths results") {
  rths::test::TempDir dir;
  const auto junk = dir.file("junk.h5", "not hdf5 at all");
  CHECK(run_cli("summary " + junk.string()) == 2);
  CHECK(run_cli("export " + junk.string()) == 2);
  CHECK(run_cli("summary " + (dir.path() / "missing.h5").string()) == 2);
}

TEST_CASE("summary, export and report read a running study from its journal, say partial, and leave it undisturbed") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 15, 8.0);
  const std::string study = (dir.path() / "study.toml").string();
  const auto ref = dir.path() / "ref.h5";
  REQUIRE(run_cli("run " + study + " --threads 2 --progress none --output " + ref.string()) == 0);
  REQUIRE(run_cli("export " + ref.string() + " -o " + (dir.path() / "ref.csv").string()) == 0);

  const auto out = dir.path() / "running.h5";
  const auto journal = dir.path() / "running.h5.journal";
  const auto notify = dir.path() / "held";
  const pid_t child = rths::test::spawn({"run", study, "--threads", "2", "--progress", "none", "--batch-runs", "4",
                                         "--output", out.string()},
                                        rths::test::hold_env("commit-2", notify));
  KillAtExit guard{child};
  int code = 0;
  REQUIRE(rths::test::wait_for_hold(child, notify, &code));
  // The child holds after its 2nd commit: the journal has those runs, and no results file exists.
  REQUIRE_FALSE(std::filesystem::exists(out));
  const std::string journal_before = slurp(journal);
  const std::string json_path = (dir.path() / "partial.json").string();
  REQUIRE(run_cli("summary " + out.string() + " --format json --threshold J4=20", json_path) == 0);
  const auto tables = nlohmann::json::parse(slurp(json_path));
  const rths::ResultsFile partial = rths::read_results_so_far(out);
  const std::uint64_t done = partial.runs_done();
  const std::uint64_t total = partial.run_index().num_runs();
  CHECK(done >= 2);
  CHECK(done < total);
  REQUIRE(tables.size() == 4);  // statistics, run outcomes, stability, the threshold
  for (const auto& t : tables) {
    CHECK(t["partial"] == true);
    CHECK_THAT(t["title"].get<std::string>(), Catch::Contains(fmt::format("partial: {} of {} runs", done, total)));
  }
  REQUIRE(run_cli("export " + out.string() + " -o " + (dir.path() / "partial.csv").string()) == 0);
  const std::string csv = slurp(dir.path() / "partial.csv");
  std::size_t pending = 0;
  for (std::size_t p = csv.find(",pending,"); p != std::string::npos; p = csv.find(",pending,", p + 1)) ++pending;
  CHECK(pending == total - done);
  REQUIRE(run_cli("report " + out.string() + " --out " + (dir.path() / "report").string() + " --no-figures") == 0);
  CHECK_THAT(slurp(dir.path() / "report" / "README.md"), Catch::Contains(fmt::format("partial: {} of {} runs", done, total)));
  CHECK_THAT(slurp(dir.path() / "report" / "summary.md"), Catch::Contains("partial:"));
  // Reading changed nothing: the journal is byte for byte as before, and the study goes on.
  CHECK(slurp(journal) == journal_before);
  kill(child, SIGKILL);
  CHECK(rths::test::wait_exit(child) == -SIGKILL);
  guard.pid = 0;
  REQUIRE(run_cli("run " + study + " --threads 2 --progress none --output " + out.string()) == 0);
  REQUIRE(run_cli("export " + out.string() + " -o " + (dir.path() / "resumed.csv").string()) == 0);
  CHECK(slurp(dir.path() / "resumed.csv") == slurp(dir.path() / "ref.csv"));
  REQUIRE(run_cli("summary " + out.string() + " --format json", json_path) == 0);
  CHECK_FALSE(nlohmann::json::parse(slurp(json_path))[0].contains("partial"));
  CHECK(run_cli("summary " + (dir.path() / "nothing.h5").string()) != 0);
}

TEST_CASE("rths run started by mpirun without an MPI module next to it says so, and writes nothing") {
  // MPI is a module (librths_mpi.so) that only `rths run` under mpirun loads. An rths with no
  // module beside it (a copy of the executable elsewhere) must refuse, not run the whole study
  // on every rank.
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 2, 2.0);
  const auto exe = dir.path() / "bin" / "rths";
  std::filesystem::create_directories(exe.parent_path());
  std::filesystem::copy_file(RTHS_EXECUTABLE, exe);
  std::filesystem::permissions(exe, std::filesystem::perms::owner_all);
  const auto err = dir.path() / "err.txt", out = dir.path() / "out.h5";
  const int code = rths::test::wait_exit(rths::test::spawn_program(
      exe.string(), {"run", (dir.path() / "study.toml").string(), "--progress", "none", "--output", out.string()},
      {"OMPI_COMM_WORLD_SIZE=2"}, RLIM_INFINITY, err));
  CHECK(code == 2);
  CHECK_THAT(slurp(err), Catch::Contains("no MPI module") && Catch::Contains("librths_mpi.so"));
  CHECK_FALSE(std::filesystem::exists(out));
  // Every other command runs without it (and without MPI loaded).
  CHECK(rths::test::wait_exit(rths::test::spawn_program(exe.string(), {"--version"})) == 0);
}
