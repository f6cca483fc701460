// Campaigns through the batched kernel, run as a user runs them: results do not depend on the
// instruction set dispatched, nor on how the runs fall into batches.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "campaign_fixture.hpp"
#include "rths/simulation/batch.hpp"
#include "child_process.hpp"

using namespace rths;

namespace {

std::string export_of(const std::filesystem::path& results, const std::filesystem::path& csv) {
  REQUIRE(test::wait_exit(test::spawn({"export", results.string(), "-o", csv.string()})) == 0);
  return test::slurp(csv);
}

/// The rows of an export whose sample index is below `samples`.
std::string rows_below(const std::string& csv, int samples) {
  std::istringstream in(csv);
  std::string line, out;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (std::stoi(line.substr(0, line.find(','))) < samples) out += line + "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("a study's results are the same whichever instruction set the kernel dispatches") {
  test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << test::small_study(dir, test::kSanitized ? 9 : 17, 6.0);
  const std::string study = (dir.path() / "study.toml").string();
  const auto best = dir.path() / "best.h5", baseline = dir.path() / "baseline.h5";
  REQUIRE(test::wait_exit(test::spawn({"run", study, "--progress", "none", "--output", best.string()})) == 0);
  REQUIRE(test::wait_exit(test::spawn({"run", study, "--progress", "none", "--output", baseline.string()},
                                      {"RTHS_SIMD_TARGET=baseline"})) == 0);
  CHECK(export_of(best, dir.path() / "best.csv") == export_of(baseline, dir.path() / "baseline.csv"));
  // A target that does not exist is refused with the names of those that do.
  const auto err = dir.path() / "err.txt";
  CHECK(test::wait_exit(test::spawn({"run", study, "--progress", "none", "--overwrite", "--output",
                                     (dir.path() / "x.h5").string()},
                                    {"RTHS_SIMD_TARGET=quantum"}, RLIM_INFINITY, err)) != 0);
  CHECK_THAT(test::slurp(err), Catch::Contains("RTHS_SIMD_TARGET='quantum'") && Catch::Contains("baseline"));
  // A single run refuses it too, as an input error (exit 2), not as the controller's error.
  CHECK(test::wait_exit(test::spawn({"simulate", "--controller", "pi-p"}, {"RTHS_SIMD_TARGET=quantum"}, RLIM_INFINITY,
                                    err)) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("rths: error: RTHS_SIMD_TARGET='quantum'"));
}

TEST_CASE("a 64-plant and a 21-plant study agree bit for bit on the runs they share") {
  test::TempDir dir;
  const int big = test::kSanitized ? 24 : 63, small = 20;  // perturbed plants (+ the nominal one)
  std::ofstream(dir.path() / "big.toml") << test::small_study(dir, big, 6.0);
  std::ofstream(dir.path() / "small.toml") << test::small_study(dir, small, 6.0);
  const auto a = dir.path() / "big.h5", b = dir.path() / "small.h5";
  REQUIRE(test::wait_exit(test::spawn({"run", (dir.path() / "big.toml").string(), "--progress", "none", "--threads",
                                       "2", "--output", a.string()})) == 0);
  REQUIRE(test::wait_exit(test::spawn({"run", (dir.path() / "small.toml").string(), "--progress", "none",
                                       "--threads", "1", "--output", b.string()})) == 0);
  const std::string shared_big = rows_below(export_of(a, dir.path() / "big.csv"), small + 1);
  const std::string shared_small = rows_below(export_of(b, dir.path() / "small.csv"), small + 1);
  CHECK(std::count(shared_small.begin(), shared_small.end(), '\n') == (small + 1) * 4);
  CHECK(shared_big == shared_small);
}

TEST_CASE("a single run gives the same bits whichever instruction set it is dispatched to") {
  // simulate()'s 1-lane loop of PI-P and SMC is compiled once per instruction set and dispatched
  // like the batch. `rths simulate --format json` prints every value with the digits that give
  // its double back, so equal texts are equal bits.
  test::TempDir dir;
  const std::vector<std::vector<std::string>> runs = {
      {"--controller", "pi-p", "--case", "2", "--motion", "kobe", "--a3", "3.1", "--ke", "1.25e6", "--fidelity",
       "simulink"},
      {"--controller", "smc", "--case", "3", "--motion", "chirp", "--beta1", "440", "--seed", "7"}};
  auto targets = simd_targets_supported();
  if (test::kSanitized) targets.clear();  // see "the bitwise tests hold with every instruction set"
  targets.emplace_back("baseline");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    auto json = [&](const std::string& target) {
      const auto out = dir.path() / ("run" + std::to_string(r) + "-" + target + ".json");
      std::string command = std::string(RTHS_EXECUTABLE) + " simulate --format json";
      for (const auto& a : runs[r]) command += " " + a;
      command += " > " + out.string();
      const std::vector<std::string> env =
          target.empty() ? std::vector<std::string>{} : std::vector<std::string>{"RTHS_SIMD_TARGET=" + target};
      REQUIRE(test::wait_exit(test::spawn_program("/bin/sh", {"-c", command}, env)) == 0);
      return test::slurp(out);
    };
    const std::string best = json("");
    REQUIRE_THAT(best, Catch::Contains("\"J4\""));
    for (const auto& target : targets) {
      INFO(runs[r][1] << " with RTHS_SIMD_TARGET=" << target);
      CHECK(json(target) == best);
    }
  }
}

TEST_CASE("RTHS_SIMD_TARGET pins what every dispatch runs") {
  // `rths --version` names the target a dispatched function reports it runs in, after rths has
  // asked Highway which targets the machine supports (asking reset the dispatch to the best
  // target, ignoring the pin, until rths set it again).
  test::TempDir dir;
  auto targets = simd_targets_supported();
  REQUIRE_FALSE(targets.empty());
  for (const auto& target : targets) {
    const auto out = dir.path() / ("version-" + target + ".txt");
    const std::string command = std::string(RTHS_EXECUTABLE) + " --version > " + out.string();
    REQUIRE(test::wait_exit(test::spawn_program("/bin/sh", {"-c", command}, {"RTHS_SIMD_TARGET=" + target})) == 0);
    INFO(test::slurp(out));
    CHECK_THAT(test::slurp(out), Catch::Contains("in use: " + target + " "));
  }
}
