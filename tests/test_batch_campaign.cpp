// Campaigns through the batched kernel, run as a user runs them: results do not depend on the
// instruction set dispatched, nor on how the runs fall into batches.
#include <catch2/catch.hpp>

#include <sstream>

#include "campaign_fixture.hpp"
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
