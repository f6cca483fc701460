// rths reliability on the engine: subset simulation against a Monte Carlo of 20,000 runs where
// P_f is between 1e-3 and 1e-2; the same file for 1 and 2 threads; resume after kill -9 at a
// held journal commit; bad [reliability] tables; the summary of a reliability file.
#include <catch2/catch.hpp>
#include <csignal>
#include <cstdlib>
#include <sys/wait.h>
#include <cstring>
#include <fmt/core.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/error.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/reliability/engine_limit_state.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/stability/stability_study.hpp"
#include "test_util.hpp"

using Catch::Matchers::Contains;

namespace {

using rths::test::same_bits;

using rths::test::run_cli;

/// PI-P on case 1, 6 s of El Centro: J4 above 28.55 % on about 0.4 % of the benchmark's plants (numerics version 3; 28.75 % before).
std::string reliability_study(const rths::test::TempDir& dir, const std::string& method_lines) {
  std::string text = rths::test::small_study(dir, 0);
  text.replace(text.find("cases = [1, 3]"), 14, "cases = [1]");
  text.replace(text.find("[controllers.SMC]\ntype = \"smc\"\n"), 30, "");
  return text + "[reliability]\nfailure = [\"not-ok\", \"J4 > 28.55\"]\nseed = 11\n" + method_lines;
}

rths::ReliabilityFile run(const rths::test::TempDir& dir, const std::string& name, const std::string& text, int threads) {
  const auto path = dir.path() / (name + ".toml");
  std::ofstream(path) << text;
  rths::ReliabilityOptions o;
  o.threads = threads;
  o.output = dir.path() / (name + ".h5");
  return rths::run_reliability(rths::Study::from_file(path), o);
}

}  // namespace

TEST_CASE("subset simulation on the engine agrees with a Monte Carlo of 20,000 runs, for any thread count") {
  const rths::test::TempDir dir;
  // The sanitizer build (several times slower) runs 200 plants a level and 500 of the Monte
  // Carlo, and checks the code, not the statistics: the same bits as here, which the optimized
  // build compares.
  const std::string subset = std::string("method = \"subset\"\nsamples_per_level = ") + (rths::test::kSanitized ? "200" : "500") +
                             "\nconditional_probability = 0.1\n";
  const auto s1 = run(dir, "subset1", reliability_study(dir, subset), 1);
  const auto s2 = run(dir, "subset2", reliability_study(dir, subset), 2);
  REQUIRE(s1.estimates.size() == 1);
  const auto& e = s1.estimates[0];
  CHECK(same_bits(e.probability, s2.estimates[0].probability));
  CHECK(same_bits(e.cov, s2.estimates[0].cov));
  CHECK(e.level_g == s2.estimates[0].level_g);
  const std::uint64_t n_mc = rths::test::kSanitized ? 500 : 20000;
  const auto mc = run(dir, "mc", reliability_study(dir, "method = \"monte-carlo\"\nsamples = " + std::to_string(n_mc) + "\n"), 2)
                      .estimates[0];
  INFO("subset P_f " << e.probability << " (CoV " << e.cov << ", " << e.runs << " runs, " << e.levels << " levels); Monte Carlo "
                     << mc.probability << " [" << mc.ci95_low << ", " << mc.ci95_high << "]");
  CHECK(mc.runs == n_mc);
  CHECK(e.runs < 2000);
  if (!rths::test::kSanitized) {
    CHECK(mc.probability > 1e-3);
    CHECK(mc.probability < 1e-2);
    // The two intervals overlap: subset's ± 2 CoV, Monte Carlo's exact 95 %.
    CHECK(e.probability * (1.0 - 2.0 * e.cov) <= mc.ci95_high);
    CHECK(e.probability * (1.0 + 2.0 * e.cov) >= mc.ci95_low);
  }
  // FORM and the worst case on the same limit state.
  const auto form = run(dir, "form", reliability_study(dir, "method = \"form\"\nbudget = 150\n"), 2).estimates[0];
  CHECK(form.beta > 1.5);
  CHECK(form.beta < 4.0);
  REQUIRE(form.point.size() == 4);
  CHECK(form.point_g == Approx(0.0).margin(0.02));
  const auto worst = run(dir, "worst", reliability_study(dir, "method = \"worst-case\"\nbox = \"3-sigma\"\nbudget = 120\n"), 2)
                         .estimates[0];
  CHECK(worst.point_g < 0.0);  // three sigmas hold a failing plant when beta is below 3
  CHECK(worst.point_status == "ok");
}

TEST_CASE("a plant's limit state over every case and motion is the smallest of its single-test values") {
  const rths::test::TempDir dir;
  std::string text = rths::test::small_study(dir, 0);  // cases 1 and 3
  std::ofstream(dir.path() / "second.csv") << rths::test::slurp(dir.path() / "quake.csv");
  text.replace(text.find("motions = [\"quake.csv\"]"), 23, "motions = [\"quake.csv\", \"second.csv\"]");
  text += "[reliability]\nfailure = [\"not-ok\", \"J4 > 30\"]\nseed = 4\n";
  const rths::Study study = rths::Study::from_text(text, (dir.path() / "s.toml").string(), dir.path());
  const rths::Campaign campaign(study);
  const auto scenarios = rths::every_scenario(study);
  REQUIRE(scenarios.size() == 4);
  CHECK(scenarios[1].case_index == 0);
  CHECK(scenarios[1].motion == 1);
  CHECK(scenarios[2].case_index == 1);
  CHECK(scenarios[2].motion == 0);
  rths::EngineLimitState series(campaign, 0, scenarios, study.reliability->failure);
  CHECK(series.runs_per_point() == 4);
  const std::size_t d = series.dimension(), n = 11;  // more than one batch of lanes
  std::vector<double> u(n * d);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = 2.5 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  std::vector<double> g(n);
  tbb::task_arena(2).execute([&] { series.evaluate(u, g); });
  std::vector<double> smallest(n, std::numeric_limits<double>::infinity());
  std::vector<double> largest(n, -std::numeric_limits<double>::infinity());
  std::vector<int> argmin(n, -1);
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    rths::EngineLimitState single(campaign, 0, scenarios[k].case_index, scenarios[k].motion, study.reliability->failure,
                                  scenarios[k].noise);
    std::vector<double> gk(n);
    tbb::task_arena(1).execute([&] { single.evaluate(u, gk); });
    for (std::size_t i = 0; i < n; ++i) {
      largest[i] = std::max(largest[i], gk[i]);
      if (gk[i] < smallest[i]) {
        smallest[i] = gk[i];
        argmin[i] = static_cast<int>(k);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    INFO("point " << i << ": the smallest in scenario " << argmin[i] << ": " << g[i] << ", largest " << largest[i]);
    CHECK(same_bits(g[i], smallest[i]));
  }
  // The scenarios differ, so the smallest is a choice: some point's value is above its minimum elsewhere.
  std::size_t chosen = 0;
  for (std::size_t i = 0; i < n; ++i) chosen += largest[i] > smallest[i] ? 1 : 0;
  CHECK(chosen > 0);
}

TEST_CASE("rths reliability resumes after kill -9 to the same estimate, and rths summary reads its file") {
  const rths::test::TempDir dir;
  const auto study = (dir.path() / "rel.toml").string();
  std::ofstream(study) << reliability_study(dir, "method = \"subset\"\nsamples_per_level = 200\nconditional_probability = 0.1\n");
  const auto ref = dir.path() / "not-yet" / "ref.h5";  // a folder that does not exist yet is created
  REQUIRE(run_cli("reliability " + study + " --progress none --output " + ref.string()) == 0);
  const auto reference = rths::ReliabilityFile::read(ref);
  const auto out = dir.path() / "killed.h5";
  const auto notify = dir.path() / "held";
  const pid_t child = rths::test::spawn({"reliability", study, "--progress", "none", "--output", out.string()},
                                        rths::test::hold_env("reliability-commit-5", notify));
  int code = 0;
  REQUIRE(rths::test::wait_for_hold(child, notify, &code));
  // A second process on the same output is refused while the first holds the journal.
  const auto journal_before = rths::test::slurp(out.string() + ".journal");
  const auto err = dir.path() / "second.log";
  CHECK(rths::test::wait_exit(rths::test::spawn({"reliability", study, "--progress", "none", "--output", out.string()},
                                                {}, RLIM_INFINITY, err)) == 2);
  CHECK_THAT(rths::test::slurp(err), Contains(fmt::format("another rths process (pid {})", child)) &&
                                         Contains("is running this study into the same reliability file") &&
                                         Contains("its own --output"));
  CHECK(rths::test::slurp(out.string() + ".journal") == journal_before);  // the second touched nothing
  kill(child, SIGKILL);
  CHECK(rths::test::wait_exit(child) == -SIGKILL);
  CHECK_FALSE(std::filesystem::exists(out));
  REQUIRE(std::filesystem::exists(out.string() + ".journal"));
  const auto log = dir.path() / "resume.log";
  const pid_t again = rths::test::spawn({"reliability", study, "--threads", "1", "--progress", "none", "--output", out.string()},
                                        {}, RLIM_INFINITY, log);
  REQUIRE(rths::test::wait_exit(again) == 0);
  CHECK_THAT(rths::test::slurp(log), Contains("resuming: "));
  CHECK_FALSE(std::filesystem::exists(out.string() + ".journal"));
  const auto resumed = rths::ReliabilityFile::read(out);
  CHECK(same_bits(resumed.estimates[0].probability, reference.estimates[0].probability));
  CHECK(resumed.estimates[0].runs == reference.estimates[0].runs);
  // rths summary REL.h5 --format json: the keys, null where the method has no such figure.
  const auto json_path = dir.path() / "rel.json";
  REQUIRE(run_cli("summary " + out.string() + " --format json", json_path.string()) == 0);
  const auto tables = nlohmann::ordered_json::parse(rths::test::slurp(json_path));
  REQUIRE(tables.size() == 1);
  const auto& row = tables[0]["rows"][0];
  std::vector<std::string> keys;
  for (const auto& [k, v] : row.items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"controller", "case", "motion", "method", "failure probability", "CoV", "CI95 low",
                                         "CI95 high", "runs", "levels", "beta"});
  CHECK(row["CI95 low"].is_null());
  CHECK(row["failure probability"].get<double>() == resumed.estimates[0].probability);
}

TEST_CASE("bad [reliability] tables are refused with the key named") {
  const rths::test::TempDir dir;
  const auto refused = [&](const std::string& lines, const std::string& message) {
    INFO(lines);
    std::string text = rths::test::small_study(dir, 0) + "[reliability]\n" + lines;
    CHECK_THROWS_WITH(rths::Study::from_text(text, "s.toml", dir.path()), Contains(message));
  };
  refused("failure = [\"J4 > 20\", \"speed < 3\"]\n", "key 'reliability.failure': 'speed < 3': unknown quantity 'speed'");
  refused("failure = [\"J4 < 20\"]\n", "a criterion fails above its threshold");
  refused("failure = []\n", "key 'reliability.failure': expected a non-empty array");
  refused("method = \"subset\"\n", "missing key 'failure'");
  refused("failure = [\"not-ok\"]\nconditional_probability = 0.6\n",
          "key 'reliability.conditional_probability': got 0.6, expected a value in (0, 0.5]");
  refused("failure = [\"not-ok\"]\nsamples_per_level = 0\n", "key 'reliability.samples_per_level': got 0, expected 10..10000000");
  refused("failure = [\"not-ok\"]\nsamples = 0\n", "key 'reliability.samples': got 0");
  refused("failure = [\"not-ok\"]\nmethod = \"importance\"\n", "expected monte-carlo, subset, form or worst-case");
  refused("failure = [\"not-ok\"]\nbox = \"three sigma\"\n", "key 'reliability.box'");
  refused("failure = [\"not-ok\"]\nbox = [0.1, 0.8]\n", "expected [q, 1 - q]");
  refused("failure = [\"not-ok\"]\nlevels = 3\n", "reliability.levels");
}

TEST_CASE("subset simulation sees a loss of stability: 'unstable' and 'not-ok' against Monte Carlo", "[stability]") {
  // The margin-tuned PI-P (kp = 3.419, ki = 197.4) in case 4 loses stability on about 1e-3 of the
  // benchmark's plants (low k_e and beta2). Subset simulation follows the stability grade there:
  // 'unstable' against the linear analysis of 20,000 plants, 'not-ok' (12 s of El Centro: the
  // faster-growing of those plants reach the force limit) against 20,000 simulated runs.
  const rths::test::TempDir dir;
  // 'unstable' reads the linear analysis only, whatever the record's length: the sanitizer build
  // (which skips the simulated Monte Carlo of 'not-ok') simulates 3 s of it, with the same estimates.
  std::string text = rths::test::small_study(dir, 0, rths::test::kSanitized ? 3.0 : 12.0);
  text.replace(text.find("cases = [1, 3]"), 14, "cases = [4]");
  const std::string both = "[controllers.PI-P]\ntype = \"pi-p\"\n[controllers.SMC]\ntype = \"smc\"\n";
  text.replace(text.find(both), both.size(), "[controllers.PI-P-tuned]\ntype = \"pi-p\"\nkp = 3.419\nki = 197.4\n");
  // The sanitizer build checks the code on smaller samples, not the statistics (the same bits as
  // the optimized build, which compares them).
  const std::uint64_t n_mc = rths::test::kSanitized ? 2000 : 20000;
  const std::string subset = std::string("method = \"subset\"\nsamples_per_level = ") + (rths::test::kSanitized ? "200" : "500") +
                             "\nconditional_probability = 0.1\nmax_levels = 8\n";
  const auto study_with = [&](const std::string& failure, const std::string& method) {
    return text + "[reliability]\nfailure = [\"" + failure + "\"]\nseed = 21\n" + method;
  };
  // 'unstable' by the linear analysis alone: P(unstable) over 20,000 plants.
  const auto path = dir.path() / "stab.toml";
  std::ofstream(path) << study_with("unstable", subset);
  rths::StabilityStudyOptions so;
  so.samples = n_mc;
  so.threads = 2;
  so.delay_margin = false;
  const auto linear = rths::run_stability_study(rths::Study::from_file(path), so);
  std::uint64_t unstable = 0;
  for (double s : linear.groups.at(0).stability_margin_per_s) unstable += s <= 0.0;
  const double p_linear = static_cast<double>(unstable) / static_cast<double>(n_mc);
  const auto by_subset = run(dir, "unstable", study_with("unstable", subset), 2).estimates.at(0);
  INFO("unstable: subset " << by_subset.probability << " (CoV " << by_subset.cov << ", " << by_subset.runs
                           << " runs); linear Monte Carlo " << p_linear << " (" << unstable << " of " << n_mc << ")");
  CHECK(by_subset.runs <= 3000);
  if (!rths::test::kSanitized) {
    CHECK(unstable >= 10u);
    CHECK(by_subset.probability > p_linear / 3.0);
    CHECK(by_subset.probability < p_linear * 3.0);
  }
  // Three replicates: the first is the estimate above; all three in the file with their spread.
  const auto three = run(dir, "unstable3", study_with("unstable", subset + "replicates = 3\n"), 2);
  const auto& r3 = three.estimates.at(0);
  REQUIRE(r3.replicate_probability.size() == 3);
  CHECK(same_bits(r3.replicate_probability[0], by_subset.probability));
  CHECK(r3.replicate_probability[1] != r3.replicate_probability[0]);
  CHECK(r3.probability == Approx((r3.replicate_probability[0] + r3.replicate_probability[1] + r3.replicate_probability[2]) / 3));
  CHECK(std::isfinite(r3.replicate_spread));
  if (!rths::test::kSanitized) CHECK(r3.warning.empty());  // they agree
  const auto back = rths::ReliabilityFile::read(dir.path() / "unstable3.h5").estimates.at(0);
  CHECK(back.replicate_probability == r3.replicate_probability);
  CHECK(same_bits(back.replicate_spread, r3.replicate_spread));
  if (rths::test::kSanitized) return;  // the simulated Monte Carlo below takes minutes there
  // 'not-ok' by simulation.
  const auto not_ok = run(dir, "notok", study_with("not-ok", subset), 2).estimates.at(0);
  const auto mc = run(dir, "notok-mc", study_with("not-ok", "method = \"monte-carlo\"\nsamples = 20000\n"), 2).estimates.at(0);
  INFO("not-ok: subset " << not_ok.probability << " (CoV " << not_ok.cov << ", " << not_ok.runs << " runs); Monte Carlo "
                         << mc.probability << " [" << mc.ci95_low << ", " << mc.ci95_high << "]");
  CHECK(mc.probability > 1e-4);
  CHECK(not_ok.probability > mc.probability / 3.0);
  CHECK(not_ok.probability < mc.probability * 3.0);
  CHECK(not_ok.runs <= 3000);
}
