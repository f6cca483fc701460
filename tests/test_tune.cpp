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
#include "rths/tune/best_study.hpp"
#include "rths/tune/tuner.hpp"

using Catch::Matchers::Contains;

namespace {

rths::Criteria with_j(int j, double v) {
  rths::Criteria c;
  c[j] = v;
  return c;
}

using rths::test::same_bits;

/// A small tuning study: 6 s of El Centro, case 1, 6 plants; PI-P's kp up to 6 reaches the
/// actuator's force limit on some plants, so the search meets an infeasible region. Its
/// [reliability] table keeps the validation's subset simulation small (kValidationPerLevel plants per level).
/// The validation's subset simulation: plants per level. The sanitizer build (several times
/// slower) runs 40, the same code paths; the optimized build the study's 100.
constexpr int kValidationPerLevel = rths::test::kSanitized ? 40 : 100;
/// A tuning whose validation P_f a test does not read: the sanitizer build skips that subset
/// simulation (the margin-constraint test checks it there; the optimized build runs it everywhere).
const std::string kUncheckedReliability = rths::test::kSanitized ? "validation_reliability = false\n" : "";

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
[reliability]
failure = ["not-ok"]
samples_per_level = {}
max_levels = 2
seed = 3
)T",
                      budget, tune_extra, kValidationPerLevel);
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
    CHECK(same_bits(x.violation, y.violation));
    REQUIRE(x.constraint_values.size() == y.constraint_values.size());
    for (std::size_t k = 0; k < x.constraint_values.size(); ++k) CHECK(same_bits(x.constraint_values[k], y.constraint_values[k]));
  }
  CHECK(a.best == b.best);
  REQUIRE(a.validation.size() == b.validation.size());
  for (std::size_t i = 0; i < a.validation.size(); ++i) {
    CHECK(same_bits(a.validation[i].objective, b.validation[i].objective));
    CHECK(same_bits(a.validation[i].reliability.probability, b.validation[i].reliability.probability));
    CHECK(a.validation[i].reliability.plants == b.validation[i].reliability.plants);
  }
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
  CHECK(ok.tune->constraints.empty());
  CHECK(ok.tune->validation_reliability);

  // Constraints: an array of STATISTIC(QUANTITY) >= or <= a number.
  const std::string head = "[tune]\ncontroller = \"PI-P\"\nobjective = \"p95(J4)\"\nbudget = 10\n";
  expect_error(head + "constraints = \"min(force_margin) >= 0.2\"\n" + params, "key 'tune.constraints': expected an array");
  expect_error(head + "constraints = [\"min(force_margin) > 0.2\"]\n" + params,
               "key 'tune.constraints': 'min(force_margin) > 0.2': expected '>=' or '<=' after 'min(force_margin)'");
  expect_error(head + "constraints = [\"median(J4) <= 40\"]\n" + params,
               "key 'tune.constraints': 'median(J4) <= 40': unknown statistic 'median'");
  expect_error(head + "constraints = [\"max(J10) <= 40\"]\n" + params, "unknown quantity 'J10'");
  expect_error(head + "constraints = [\"max(J4) <= forty\"]\n" + params, "'forty' is not a finite number");
  expect_error(head + "constraints = [\"cvar95(force_margin) >= 0.1\"]\n" + params, "bound min(force_margin)");
  expect_error(head + "constraints = [\"max(J4)\"]\n" + params, "expected '>=' or '<='");
  expect_error(head + "validation_reliability = 1\n" + params, "key 'tune.validation_reliability'");
  const auto constrained = rths::Study::from_text(
      base + head + "constraints = [\"min(force_margin) >= 0.2\", \" max( J4 )<=40 \", \"p95(J2) <= 5\"]\n"
                    "validation_reliability = false\n" + params,
      "s.toml", dir.path());
  REQUIRE(constrained.tune);
  REQUIRE(constrained.tune->constraints.size() == 3);
  CHECK(constrained.tune->constraints[0].text() == "min(force_margin) >= 0.2");
  CHECK(constrained.tune->constraints[1].text() == "max(J4) <= 40");
  CHECK(constrained.tune->constraints[2].text() == "p95(J2) <= 5");
  CHECK(constrained.tune->constraints[0].at_least);
  CHECK_FALSE(constrained.tune->constraints[1].at_least);
  CHECK_FALSE(constrained.tune->validation_reliability);
}

TEST_CASE("a constraint takes criteria over the ok runs and margins over every run, and misses in units of its bound") {
  std::vector<rths::RunRecord> runs(4);
  for (std::size_t i = 0; i < 3; ++i) {
    runs[i].criteria[3] = 10.0 * static_cast<double>(i + 1);  // J4 = 10, 20, 30
    runs[i].force_margin = 0.5 - 0.1 * static_cast<double>(i);  // 0.5, 0.4, 0.3
  }
  runs[3].status = rths::RunStatus::kForceLimit;  // finished, with criteria, but not ok
  runs[3].criteria[3] = 100.0;
  runs[3].force_margin = -0.1;
  std::string why;
  const auto parse = [&](const char* text) {
    const auto c = rths::parse_tune_constraint(text, &why);
    INFO(text << ": " << why);
    REQUIRE(c);
    return *c;
  };
  const auto max_j4 = parse("max(J4) <= 40");
  CHECK(max_j4.value(runs) == 30.0);  // not 100: that run reached the force limit
  CHECK(max_j4.violation(30.0) == 0.0);
  CHECK(parse("max(J4) <= 20").violation(30.0) == Approx(0.5));  // (30 - 20) / 20
  const auto margin = parse("min(force_margin) >= 0.2");
  CHECK(margin.value(runs) == -0.1);  // every run's margin, the stopped one's too
  CHECK(margin.violation(-0.1) == Approx(1.5));  // (0.2 + 0.1) / 0.2
  CHECK(margin.violation(0.2) == 0.0);
  CHECK(parse("mean(J4) <= 0").violation(20.0) == Approx(20.0));  // a bound of 0: in the quantity's unit
  CHECK(parse("p50(J4) >= 25").value(runs) == Approx(20.0));
  // No ok run: a criterion's statistic cannot be taken, which is worse than any measured miss.
  std::vector<rths::RunRecord> stopped(2);
  for (auto& r : stopped) r.status = rths::RunStatus::kDiverged;
  CHECK(std::isnan(max_j4.value(stopped)));
  CHECK(max_j4.violation(max_j4.value(stopped)) == rths::TuneConstraint::kUnmeasured);
}

TEST_CASE("feasible sets rank by objective, infeasible ones below them by violation") {
  const auto evaluation = [](bool feasible, double violation, double objective) {
    rths::TuneEvaluation e;
    e.feasible = feasible;
    e.violation = violation;
    e.objective = objective;
    return e;
  };
  const auto feasible = evaluation(true, 0.0, 50.0);
  const auto near = evaluation(false, 0.1, 5.0);  // misses a constraint by a little, excellent objective
  const auto far = evaluation(false, 2.0, 1.0);
  CHECK(rths::better_evaluation(feasible, near));
  CHECK(rths::better_evaluation(near, far));  // the smaller violation first, whatever the objective
  CHECK_FALSE(rths::better_evaluation(far, near));
  CHECK(rths::better_evaluation(evaluation(false, 0.1, 4.0), near));  // equal violation: the objective
  CHECK(rths::best_evaluation_index({far, near, feasible, evaluation(true, 0.0, 60.0)}) == 2);
  CHECK(rths::best_evaluation_index({far, near}) == 1);
}

TEST_CASE("rths tune respects bounds, avoids the force-limit region, and is deterministic for any thread count") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "tune.toml") << tune_study(dir, kUncheckedReliability);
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
  // The sanitizer build stops here: the thread count's independence and the grid below are
  // statistics of the same code, checked in the optimized build (they were half this test's time).
  if (rths::test::kSanitized) return;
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

TEST_CASE("rths tune with a margin constraint keeps the margin, ranks misses by violation, and validates with P_f") {
  rths::test::TempDir dir;
  // First without a binding constraint ("min(force_margin) >= -10" holds for every run: a stopped
  // run's margin is in [-2, -1]), to learn the best set's margin; then asking for more than that.
  std::ofstream(dir.path() / "free.toml")
      << tune_study(dir, "constraints = [\"min(force_margin) >= -10\"]\n" + kUncheckedReliability, 30);
  const rths::TuneFile free = tune_in_process(rths::Study::from_file(dir.path() / "free.toml"), dir.path() / "free.tune.h5", 2);
  REQUIRE(free.best_evaluation().feasible);
  const double free_margin = free.best_evaluation().constraint_values.at(0);
  double widest = free_margin;  // the largest margin an evaluated all-ok set kept
  for (const auto& e : free.evaluations) {
    if (e.feasible) widest = std::max(widest, e.constraint_values.at(0));
  }
  const double bound = 0.5 * (free_margin + widest);  // the best set misses it, some evaluated set meets it
  INFO("unconstrained best margin " << free_margin << ", widest " << widest << ", bound " << bound);
  REQUIRE(widest > free_margin + 1e-3);

  std::ofstream(dir.path() / "kept.toml")
      << tune_study(dir, fmt::format("constraints = [\"min(force_margin) >= {}\", \"max(J4) <= 1000\"]\n", bound), 30);
  const rths::Study study = rths::Study::from_file(dir.path() / "kept.toml");
  const rths::TuneFile kept = tune_in_process(study, dir.path() / "kept.tune.h5", 2);
  CHECK(kept.constraints == std::vector<std::string>{fmt::format("min(force_margin) >= {}", bound), "max(J4) <= 1000"});
  const auto& best = kept.best_evaluation();
  CHECK(best.feasible);
  CHECK(best.constraint_values.at(0) >= bound);
  // Every evaluation: feasible exactly when every run is ok and both constraints hold; the
  // violation is the share not ok plus the margin's miss in units of the bound.
  std::uint64_t missed_margin_only = 0;
  for (const auto& e : kept.evaluations) {
    REQUIRE(e.constraint_values.size() == 2);
    const double miss = std::max(0.0, bound - e.constraint_values[0]) / bound;
    const double share = static_cast<double>(e.runs_not_ok) / static_cast<double>(e.runs);
    // max(J4) is over the ok runs: unmeasured when none is ok, else within its loose bound.
    const bool none_ok = e.runs_not_ok == e.runs;
    CHECK(none_ok == std::isnan(e.constraint_values[1]));
    if (!none_ok) CHECK(e.constraint_values[1] <= 1000.0);
    const double unmeasured = none_ok ? rths::TuneConstraint::kUnmeasured : 0.0;
    CHECK(e.violation == Approx(share + miss + unmeasured).margin(1e-12));
    CHECK(e.feasible == (e.runs_not_ok == 0 && e.constraint_values[0] >= bound));
    if (e.runs_not_ok == 0 && !e.feasible) ++missed_margin_only;
    if (e.feasible) CHECK(best.objective <= e.objective);
  }
  CHECK(missed_margin_only > 0);  // the constraint was active: it made all-ok sets infeasible
  // The unconstrained best point is infeasible here: the tuned set differs.
  CHECK(best.parameters != free.best_evaluation().parameters);

  // The validation: the constraints on fresh plants, and P_f by subset simulation for each entry.
  REQUIRE(kept.validation.size() == 3);
  CHECK(kept.validation_failure == std::vector<std::string>{"not-ok"});
  CHECK(kept.validation_samples_per_level == kValidationPerLevel);
  for (const auto& v : kept.validation) {
    INFO(v.label);
    CHECK(v.constraint_values.size() == 2);
    const auto& r = v.reliability;
    CHECK(r.estimated);
    CHECK(r.plants >= kValidationPerLevel);
    CHECK(r.plants <= kValidationPerLevel + 2 * (kValidationPerLevel * 9 / 10));  // two levels of p0 = 0.1
    if (r.probability > 0.0) CHECK(std::isfinite(r.cov));
    else CHECK(r.bound == Approx(0.01));  // no failure in 2 levels of p0 = 0.1
    // The margins of the validation runs are kept: the constraint's value is their minimum.
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto& run : v.run_records) smallest = std::min(smallest, run.force_margin);
    CHECK(same_bits(smallest, v.constraint_values[0]));
  }
  const rths::TuneFile read = rths::TuneFile::read(dir.path() / "kept.tune.h5");
  require_same_path(kept, read);
  CHECK(same_bits(read.validation.at(1).reliability.bound, kept.validation.at(1).reliability.bound));

  // validation_reliability = false: no subset simulation.
  std::ofstream(dir.path() / "plain.toml") << tune_study(dir, "validation_reliability = false\n", 4);
  const rths::TuneFile plain = tune_in_process(rths::Study::from_file(dir.path() / "plain.toml"), dir.path() / "plain.tune.h5", 2);
  CHECK(plain.validation_failure.empty());
  for (const auto& v : plain.validation) CHECK_FALSE(v.reliability.estimated);
}

TEST_CASE("rths tune: the best study reproduces the best objective bitwise, and a kill -9 resumes to the same path") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "tune.toml")
      << tune_study(dir, "constraints = [\"min(force_margin) >= 0.3\"]\n" + kUncheckedReliability, 24);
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
  // The constraint's value is the smallest force margin of those runs, as the results file has them.
  double smallest_margin = std::numeric_limits<double>::infinity();
  for (std::uint64_t s = 0; s < results.num_samples; ++s) {
    smallest_margin = std::min(smallest_margin, results.record(results.run_index().combination(controller, 0, 0), s).force_margin);
  }
  REQUIRE(reference.best_evaluation().constraint_values.size() == 1);
  CHECK(same_bits(smallest_margin, reference.best_evaluation().constraint_values[0]));
  CHECK(smallest_margin >= 0.3);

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
    // A second process on the same output is refused while the first holds the journal.
    const auto journal_before = rths::test::slurp(out.string() + ".journal");
    const auto err = dir.path() / ("second-" + point + ".log");
    CHECK(rths::test::wait_exit(rths::test::spawn({"tune", study, "--progress", "none", "--output", out.string()}, {},
                                                  RLIM_INFINITY, err)) == 2);
    CHECK_THAT(rths::test::slurp(err), Contains(fmt::format("another rths process (pid {})", child)) &&
                                           Contains("is running this study into the same tuning file"));
    CHECK(rths::test::slurp(out.string() + ".journal") == journal_before);  // the second touched nothing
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
