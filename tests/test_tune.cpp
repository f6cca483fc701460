// Robust tuning: the objective's grammar and statistics, the exact binomial bounds, the [tune]
// table's checks, and `rths tune` on a small study (bounds, infeasible regions, determinism,
// a coarse grid, the best study's bitwise reproduction, kill and resume).
#include <catch2/catch.hpp>
#include <csignal>
#include <cstring>
#include <fmt/core.h>
#include <fstream>
#include <tbb/task_arena.h>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/tune/tune_file.hpp"
#include "rths/study/objective.hpp"
#include "rths/stats/statistics.hpp"
#include "rths/study/study.hpp"
#include "rths/tune/tuner.hpp"

using Catch::Matchers::Contains;

namespace {

rths::Criteria with_j(int j, double v) {
  rths::Criteria c;
  c[j] = v;
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// A small tuning study: 6 s of El Centro, case 1, 6 plants; PI-P's kp up to 6 reaches the
/// actuator's force limit on some plants, so the search meets an infeasible region.
std::string tune_study(const rths::test::TempDir& dir, const std::string& tune_extra = "", int budget = 40) {
  std::string text = rths::test::small_study(dir, 6, 6.0);
  const auto at = text.find("cases = [1, 3]");
  text.replace(at, 14, "cases = [1]");
  text += fmt::format(R"T(
[tune]
controller = "PI-P"
objective = "p95(J4)"
budget = {}
seed = 5
validation_samples = 12
{}
[tune.parameters.kp]
lower = 1.0
upper = 6.0
[tune.parameters.ki]
lower = 20.0
upper = 500.0
log = true
)T",
                      budget, tune_extra);
  return text;
}

rths::TuneFile tune_in_process(const rths::Study& study, const std::filesystem::path& out, int threads) {
  rths::TuneOptions o;
  o.threads = threads;
  o.output = out;
  o.progress = rths::ProgressMode::kNone;
  return rths::run_tune(study, o);
}

void require_same_path(const rths::TuneFile& a, const rths::TuneFile& b) {
  REQUIRE(a.evaluations.size() == b.evaluations.size());
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
    const auto& x = a.evaluations[i];
    const auto& y = b.evaluations[i];
    REQUIRE(x.parameters.size() == y.parameters.size());
    for (std::size_t k = 0; k < x.parameters.size(); ++k) CHECK(same_bits(x.parameters[k], y.parameters[k]));
    CHECK(same_bits(x.objective, y.objective));
    CHECK(x.feasible == y.feasible);
    CHECK(x.runs_not_ok == y.runs_not_ok);
  }
  CHECK(a.best == b.best);
  REQUIRE(a.validation.size() == b.validation.size());
  for (std::size_t i = 0; i < a.validation.size(); ++i) CHECK(same_bits(a.validation[i].objective, b.validation[i].objective));
}

}  // namespace

TEST_CASE("objectives parse into weighted statistics of single criteria") {
  const auto o = rths::Objective::parse("mean(J2) + 0.5*p95(J4) - 2*cvar90(J4) + max(J9)");
  REQUIRE(o.terms().size() == 4);
  CHECK(o.terms()[0].statistic.kind == rths::StatisticKind::kMean);
  CHECK(o.terms()[0].criterion == 1);
  CHECK(o.terms()[1].weight == 0.5);
  CHECK(o.terms()[1].statistic.level == 95.0);
  CHECK(o.terms()[2].weight == -2.0);
  CHECK(o.terms()[2].statistic.kind == rths::StatisticKind::kCvar);
  CHECK(o.terms()[3].criterion == 8);
  CHECK(o.criteria() == std::vector<int>{1, 3, 8});
  CHECK(rths::Objective::parse("p95(J4)").terms()[0].statistic_text() == "p95(J4)");
  for (const char* bad : {"", "p95", "p95(J10)", "p101(J4)", "median(J4)", "mean(J4) mean(J2)", "cvar100(J4)",
                          "2 p95(J4)", "mean(J0)", "p95(J4) +"}) {
    INFO(bad);
    CHECK_THROWS_AS(rths::Objective::parse(bad), rths::InputError);
  }
  CHECK_THROWS_WITH(rths::Objective::parse("median(J4)"), Contains("expected mean, std, min, pNN, max or cvarNN"));
}

TEST_CASE("objective statistics: mean, percentiles as rths summary computes them, max, cvar") {
  // J4 = 1, 2, ..., 20 over 20 runs.
  std::vector<rths::Criteria> runs;
  for (int i = 1; i <= 20; ++i) runs.push_back(with_j(3, i));
  CHECK(rths::Objective::parse("mean(J4)").evaluate(runs) == Approx(10.5).epsilon(1e-15));
  CHECK(rths::Objective::parse("max(J4)").evaluate(runs) == 20.0);
  CHECK(rths::Objective::parse("p95(J4)").evaluate(runs) == Approx(19.05));  // type 7: 1 + 0.95·19
  CHECK(rths::Objective::parse("p50(J4)").evaluate(runs) == Approx(10.5));
  CHECK(rths::Objective::parse("cvar95(J4)").evaluate(runs) == 20.0);         // worst ceil(0.05·20) = 1
  CHECK(rths::Objective::parse("cvar90(J4)").evaluate(runs) == Approx(19.5));  // worst 2
  CHECK(rths::Objective::parse("cvar80(J4)").evaluate(runs) == Approx(18.5));  // worst 4
  CHECK(rths::Objective::parse("2*max(J4) - 0.5*mean(J4)").evaluate(runs) == Approx(40.0 - 5.25));
}

TEST_CASE("Clopper-Pearson bounds match published values") {
  // 0 of 64: two-sided 95 % upper limit 1 - 0.025^(1/64) = 0.0560; one-sided 1 - 0.05^(1/64) = 0.0457.
  const auto b = rths::clopper_pearson_interval(0, 64);
  CHECK(b.low == 0.0);
  CHECK(b.high == Approx(0.0560).margin(5e-5));
  CHECK(b.high == Approx(1.0 - std::pow(0.025, 1.0 / 64.0)).epsilon(1e-9));
  CHECK(rths::clopper_pearson_upper(0, 64) == Approx(1.0 - std::pow(0.05, 1.0 / 64.0)).epsilon(1e-9));
  CHECK(rths::clopper_pearson_upper(0, 64) == Approx(0.0457).margin(5e-5));
  // 5 of 20 (a textbook case): [0.0866, 0.4910].
  const auto m = rths::clopper_pearson_interval(5, 20);
  CHECK(m.low == Approx(0.0866).margin(5e-5));
  CHECK(m.high == Approx(0.4910).margin(5e-5));
  CHECK(rths::clopper_pearson_interval(20, 20).high == 1.0);
  CHECK(rths::clopper_pearson_upper(20, 20) == 1.0);
}

TEST_CASE("bad [tune] tables are refused with the key named") {
  rths::test::TempDir dir;
  const std::string base = rths::test::small_study(dir, 2);
  const auto expect_error = [&](const std::string& tune, const std::string& message) {
    INFO(tune);
    CHECK_THROWS_WITH(rths::Study::from_text(base + tune, "s.toml", dir.path()), Contains(message));
  };
  const std::string params = "[tune.parameters.kp]\nlower = 1.0\nupper = 4.0\n";
  expect_error("[tune]\ncontroller = \"PID\"\nobjective = \"p95(J4)\"\nbudget = 10\n" + params,
               "key 'tune.controller': no [controllers.PID] in this study; its controllers are PI-P, SMC");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\n[tune.parameters.kq]\nlower = 1.0\nupper = 2.0\n",
               "key 'tune.parameters.kq': controller 'PI-P' (pi-p) has no parameter 'kq'; it takes kp, ki");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\n[tune.parameters.kp]\nlower = 4.0\nupper = 1.0\n",
               "key 'tune.parameters.kp.lower': lower = 4 must be < upper = 1");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"median(J4)\"\nbudget = 10\n" + params,
               "key 'tune.objective': objective 'median(J4)': expected mean, std, min, pNN, max or cvarNN");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 0\n" + params,
               "key 'tune.budget': got 0, expected 1..100000");
  expect_error("[tune]\ncontroller = \"SMC\"\nobjective = \"p95(J4)\"\nbudget = 10\n[tune.parameters.boundary_layer]\nlower = 0.0\nupper = 1.0\n",
               "'boundary_layer' is a flag parameter; rths tune searches number parameters only");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\n[tune.parameters.kp]\nlower = 0.0\nupper = 4.0\nlog = true\n",
               "key 'tune.parameters.kp.lower': log = true needs lower > 0");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\n", "key 'tune.parameters': at least one");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\nalgorithm = \"crs2+lbfgs\"\n" + params,
               "key 'tune.algorithm': got 'crs2+lbfgs', expected GLOBAL+LOCAL");
  expect_error("[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\nbudgets = 3\n" + params,
               "key 'tune.budgets': unknown key");
  const auto ok = rths::Study::from_text(
      base + "[tune]\ncontroller = \"SMC\"\nobjective = \"mean(J2) + 0.5*p95(J4)\"\nbudget = 10\nalgorithm = \"direct-l\"\n"
             "[tune.parameters.lambda]\nlower = 10.0\nupper = 100.0\nlog = true\n",
      "s.toml", dir.path());
  REQUIRE(ok.tune);
  CHECK(ok.tune->controller_index == 1);
  CHECK(ok.tune->global_algorithm == "direct-l");
  CHECK(ok.tune->local_algorithm.empty());
  CHECK(ok.tune->parameters.at(0).log);
}

TEST_CASE("rths tune respects bounds, avoids the force-limit region, and is deterministic for any thread count") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "tune.toml") << tune_study(dir);
  const rths::Study study = rths::Study::from_file(dir.path() / "tune.toml");
  const rths::TuneFile a = tune_in_process(study, dir.path() / "a.tune.h5", 2);
  REQUIRE(a.evaluations.size() == 40);
  for (const auto& e : a.evaluations) {
    CHECK(e.parameters.at(0) >= 1.0);
    CHECK(e.parameters.at(0) <= 6.0);
    CHECK(e.parameters.at(1) >= 20.0);
    CHECK(e.parameters.at(1) <= 500.0);
  }
  // The search met the force limit (high kp) and the best set is feasible anyway.
  CHECK(a.infeasible_count() > 0);
  const auto& best = a.best_evaluation();
  CHECK(best.feasible);
  for (const auto& e : a.evaluations) {
    if (e.feasible) CHECK(best.objective <= e.objective);
  }
  // Better than the benchmark's gains on these plants, on the tuning and the validation plants.
  REQUIRE(a.validation.size() == 3);
  CHECK(a.validation[0].role == "original");
  CHECK(a.validation[1].role == "tuned");
  CHECK(a.validation[1].label == "PI-P-tuned");
  CHECK(a.validation[2].label == "SMC");
  CHECK(a.validation[1].objective < a.validation[0].objective);
  CHECK(a.validation[1].plants == 12);
  CHECK(a.validation[1].run_records.size() == 12);
  CHECK(a.validation[1].plants_not_ok_upper95 ==
        Approx(rths::clopper_pearson_upper(a.validation[1].plants_not_ok, 12)).epsilon(1e-15));

  // The file reads back as written; one thread gives the same path bit for bit.
  const rths::TuneFile read = rths::TuneFile::read(dir.path() / "a.tune.h5");
  require_same_path(a, read);
  CHECK(read.parameter_names == std::vector<std::string>{"kp", "ki"});
  const rths::TuneFile b = tune_in_process(study, dir.path() / "b.tune.h5", 1);
  require_same_path(a, b);

  // A coarse 5 x 5 grid over the same bounds (log spacing for ki) never beats the tuned objective.
  const rths::Campaign campaign(study);
  tbb::task_arena arena(2);
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 5; ++k) {
      const double kp = 1.0 + 5.0 * i / 4.0;
      const double ki = std::exp(std::log(20.0) + (std::log(500.0) - std::log(20.0)) * k / 4.0);
      rths::TuneEvaluation e;
      arena.execute([&] { e = rths::evaluate_parameters(campaign, {kp, ki}); });
      INFO("kp = " << kp << ", ki = " << ki << ": " << e.objective << (e.feasible ? "" : " (infeasible)"));
      if (e.feasible) CHECK(best.objective <= e.objective);
    }
  }
}

TEST_CASE("rths tune: the best study reproduces the best objective bitwise, and a kill -9 resumes to the same path") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "tune.toml") << tune_study(dir, "", 24);
  const std::string study = (dir.path() / "tune.toml").string();
  const auto ref = dir.path() / "ref.tune.h5";
  const auto best_study = dir.path() / "best.toml";
  const std::string exe = RTHS_EXECUTABLE;
  REQUIRE(std::system((exe + " tune " + study + " --threads 2 --progress none --output " + ref.string() +
                       " --best-study " + best_study.string() + " > " + (dir.path() / "tables.txt").string())
                          .c_str()) == 0);
  const rths::TuneFile reference = rths::TuneFile::read(ref);
  CHECK_THAT(rths::test::slurp(dir.path() / "tables.txt"), Contains("Validation on 12 fresh plants"));

  // The best study: no [tune], the original entries and PI-P-tuned; its run gives the same objective.
  const std::string best_text = rths::test::slurp(best_study);
  CHECK(best_text.find("[tune") == std::string::npos);
  CHECK_THAT(best_text, Contains("[controllers.\"PI-P-tuned\"]"));
  REQUIRE(std::system((exe + " run " + best_study.string() + " --progress none --output " +
                       (dir.path() / "best.h5").string() + " 2>/dev/null")
                          .c_str()) == 0);
  const rths::ResultsFile results = rths::ResultsFile::read(dir.path() / "best.h5");
  const auto tuned = std::find(results.controllers.begin(), results.controllers.end(), "PI-P-tuned");
  REQUIRE(tuned != results.controllers.end());
  const auto controller = static_cast<std::uint32_t>(tuned - results.controllers.begin());
  std::vector<rths::Criteria> runs;
  for (std::uint64_t s = 0; s < results.num_samples; ++s) {
    const auto j = results.criteria_of(results.run_index().combination(controller, 0, 0), s);
    rths::Criteria c;
    std::copy(j.begin(), j.end(), c.j.begin());
    runs.push_back(c);
  }
  const double recomputed = rths::Objective::parse("p95(J4)").evaluate(runs);
  CHECK(same_bits(recomputed, reference.best_evaluation().objective));

  // Kill -9 once the 7th evaluation is in the journal, and with the 5th half written (a torn
  // record, cut off on resume); each time the same command resumes to the same path.
  const auto out = dir.path() / "killed.tune.h5";
  for (const auto& [point, resumed] : {std::pair<std::string, int>{"tune-commit-7", 7}, {"tune-commit-5-half", 4}}) {
    INFO(point);
    std::filesystem::remove(out);
    const auto notify = dir.path() / ("held-" + point);
    const pid_t child = rths::test::spawn({"tune", study, "--threads", "2", "--progress", "none", "--output", out.string()},
                                          rths::test::hold_env(point, notify));
    int code = 0;
    REQUIRE(rths::test::wait_for_hold(child, notify, &code));
    kill(child, SIGKILL);
    CHECK(rths::test::wait_exit(child) == -SIGKILL);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(std::filesystem::exists(out.string() + ".journal"));
    const auto log = dir.path() / ("resume-" + point + ".log");
    const pid_t again = rths::test::spawn({"tune", study, "--threads", "1", "--progress", "none", "--output", out.string()},
                                          {}, RLIM_INFINITY, log);
    REQUIRE(rths::test::wait_exit(again) == 0);
    CHECK_THAT(rths::test::slurp(log), Contains(fmt::format("resuming: {} evaluations", resumed)));
    CHECK_FALSE(std::filesystem::exists(out.string() + ".journal"));
    require_same_path(reference, rths::TuneFile::read(out));
  }

  // The study names a motion file relative to its folder: a best study elsewhere is refused.
  const rths::test::TempDir elsewhere;
  const auto log_best = dir.path() / "best-elsewhere.log";
  const pid_t best_elsewhere =
      rths::test::spawn({"tune", study, "--progress", "none", "--output", ref.string(), "--best-study",
                         (elsewhere.path() / "best.toml").string()},
                        {}, RLIM_INFINITY, log_best);
  CHECK(rths::test::wait_exit(best_elsewhere) == 2);
  CHECK_THAT(rths::test::slurp(log_best), Contains("names files relative to its folder"));
  CHECK_FALSE(std::filesystem::exists(elsewhere.path() / "best.toml"));

  // A finished tuning is not run again; another study's is refused without --overwrite.
  const auto log2 = dir.path() / "again.log";
  const pid_t third = rths::test::spawn({"tune", study, "--progress", "none", "--output", out.string()}, {}, RLIM_INFINITY, log2);
  CHECK(rths::test::wait_exit(third) == 0);
  CHECK_THAT(rths::test::slurp(log2), Contains("already holds this study's finished tuning"));
  std::ofstream(dir.path() / "other.toml") << tune_study(dir, "", 3);
  const auto log3 = dir.path() / "other.log";
  const pid_t fourth = rths::test::spawn(
      {"tune", (dir.path() / "other.toml").string(), "--progress", "none", "--output", out.string()}, {}, RLIM_INFINITY, log3);
  CHECK(rths::test::wait_exit(fourth) == 2);
  CHECK_THAT(rths::test::slurp(log3), Contains("holds the tuning of another study"));
}

TEST_CASE("the best study keeps multi-line arrays whose lines start with a bracket, and drops exactly the tune tables") {
  // A line-by-line reading took "  [1.0, 2.0]," for a table header: inside [tune] it ended the
  // table early and left the rest of the array behind; before the first table it put `output`
  // in the middle of the array.
  const std::string text =
      "name = \"s\"\n"
      "cases = [\n  1,\n  2,\n]\n"
      "note = '''\n[tune]\nnot a header: a multi-line string'''\n"
      "output = \"old.h5\"\n"
      "[controllers.A]\ntype = \"blocks\"\n"
      "a = [\n  [-1.0, 0.0],  # a row\n  [0.0, -2.0],\n]\n"
      "[tune]\ncontroller = \"A\"\n"
      "grid = [\n  [1.0, 2.0],\n  [3.0, \"]\"],\n]\n"
      "objective = \"p95(J4)\"\n"
      "[tune.parameters.kp]\nlower = 1.0\nupper = 2.0\n"
      "[controllers.B]\ntype = \"pi-p\"\nrows = [\n  [5.0],\n]\n";
  const std::string out = rths::study_text_without_tune(text, "output = \"new.h5\"");
  CHECK(out ==
        "name = \"s\"\n"
        "cases = [\n  1,\n  2,\n]\n"
        "note = '''\n[tune]\nnot a header: a multi-line string'''\n"
        "output = \"new.h5\"\n"
        "[controllers.A]\ntype = \"blocks\"\n"
        "a = [\n  [-1.0, 0.0],  # a row\n  [0.0, -2.0],\n]\n"
        "[controllers.B]\ntype = \"pi-p\"\nrows = [\n  [5.0],\n]\n");
  // Without an output key, it goes before the first table.
  CHECK(rths::study_text_without_tune("name = \"s\"\nm = [\n  [1],\n]\n[controllers.A]\ntype = \"pi-p\"\n", "output = \"o.h5\"") ==
        "name = \"s\"\nm = [\n  [1],\n]\noutput = \"o.h5\"\n[controllers.A]\ntype = \"pi-p\"\n");
}
