// delay_tolerance_ms (rths/stability/delay_tolerance.hpp, docs/model.md §13): the bisection
// against a scan of every whole tick, the same answer whatever the batch, the thread count or
// the runs beside it, the study keys, and the tables and events that read it.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign_fixture.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/stability/delay_tolerance.hpp"
#include "rths/stability/stability_margins.hpp"
#include "rths/study/failure_event.hpp"
#include "rths/study/study.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

/// The first `seconds` of El Centro.
GroundMotion el_centro_start(double seconds) {
  const auto el = GroundMotion::benchmark("el-centro");
  std::vector<double> t, a;
  for (std::size_t i = 0; i < el.record_time_s().size() && el.record_time_s()[i] <= seconds; ++i) {
    t.push_back(el.record_time_s()[i]);
    a.push_back(el.record_accel_mps2()[i]);
  }
  return GroundMotion::from_record("el-centro-start", t, a, "the first seconds of El Centro");
}

PlantParameters plant_number(int i) {
  PlantParameters p;  // 0: nominal; then spread over the benchmark's distributions
  if (i > 0) {
    p.a3_per_s = 3.3 + 1.3 * std::sin(1.7 * i);
    p.beta2_per_s2 = 9.9976e4 + 6e3 * std::cos(2.3 * i);
    p.specimen_stiffness_N_per_m = 1.19e6 + 1e5 * std::sin(0.9 * i + 1.0);
  }
  return p;
}

}  // namespace

TEST_CASE("delay tolerance: the bisection finds what a scan of every whole tick finds, for every built-in controller and case") {
  // 6 s of El Centro (its strong motion), 3 plants, each built-in controller, cases 1-4: the
  // largest added delay d (whole ticks, up to a 20 ms cap) with which the run is ok, found by
  // simulating d = 0, 1, 2, ... until the first run that is not; the bisection must give it. A
  // scan that finds an ok run above a failing one (a non-monotone outcome) is reported by name.
  // The sanitizer build runs the same code on PI-P and SMC, case 1, one plant, a 5 ms cap (its
  // statistics of 60 scans are the optimized build's).
  const auto motion = el_centro_start(6.0);
  const DelayToleranceOptions options{test::kSanitized ? 5.0 : 20.0};
  const int plants = test::kSanitized ? 1 : 3;
  const std::vector<int> cases = test::kSanitized ? std::vector<int>{1} : std::vector<int>{1, 2, 3, 4};
  const std::vector<const char*> types =
      test::kSanitized ? std::vector<const char*>{"pi-p", "smc"} : std::vector<const char*>{"pi-p", "smc", "amb", "nsmc", "asmc"};
  int checked = 0, capped = 0;
  for (const char* type : types) {
    ControllerSpec spec;
    spec.type = type;
    const auto controller = make_controller(spec, ControllerContext{});
    for (int k : cases) {
      const Scenario scenario = Scenario::make(StructureCase::benchmark(k), motion, 0.4);
      const int cap = options.cap_ticks(scenario.dt_s);
      std::vector<PlantParameters> ps;
      std::vector<SimulationOptions> os;
      std::vector<SimulationResult> runs;
      for (int i = 0; i < plants; ++i) {
        ps.push_back(plant_number(i));
        os.push_back(SimulationOptions{});
        os.back().noise_key = {7, static_cast<std::uint64_t>(i)};
        runs.push_back(simulate(scenario, ps.back(), *controller, os.back()));
      }
      record_delay_tolerances(runs, ps, os, scenario, *controller, options);
      for (int i = 0; i < plants; ++i) {
        INFO(type << " case " << k << " plant " << i << ": bisection " << runs[i].delay_tolerance_ms << " ms");
        REQUIRE(runs[i].status == RunStatus::kOk);
        int first_failing = cap + 1;
        for (int d = 1; d <= cap; ++d) {
          const auto r = simulate(scenario, with_added_command_delay(ps[i], d, scenario.dt_s), *controller, os[i]);
          if (r.status != RunStatus::kOk) {
            first_failing = d;
            break;
          }
        }
        if (first_failing <= cap) {  // the outcome stays not ok above it (spot checks: monotone)
          for (int d : {first_failing + 1, first_failing + 4, cap}) {
            if (d > cap) continue;
            INFO("non-monotone: ok again with " << d << " ticks");
            CHECK(simulate(scenario, with_added_command_delay(ps[i], d, scenario.dt_s), *controller, os[i]).status !=
                  RunStatus::kOk);
          }
        }
        const int scanned = first_failing - 1;
        CHECK(runs[i].delay_tolerance_ms == scanned * scenario.dt_s * 1e3);
        CHECK(runs[i].delay_tolerance_capped == (scanned == cap));
        capped += runs[i].delay_tolerance_capped;
        ++checked;
      }
    }
  }
  CHECK(checked == static_cast<int>(types.size()) * plants * static_cast<int>(cases.size()));
  if (!test::kSanitized) CHECK(capped < checked);  // the cap is not what every run reports
}

TEST_CASE("delay tolerance: a run's tolerance does not depend on the runs searched beside it or the batch size") {
  const auto motion = el_centro_start(6.0);
  const Scenario scenario = Scenario::make(StructureCase::benchmark(3), motion, 0.4);
  // The sanitizer build: SMC alone, with a 5 ms cap (the same code, fewer probes).
  const DelayToleranceOptions tolerance{test::kSanitized ? 5.0 : 30.0};
  const std::vector<const char*> types =
      test::kSanitized ? std::vector<const char*>{"smc"} : std::vector<const char*>{"pi-p", "smc", "asmc"};
  for (const char* type : types) {
    ControllerSpec spec;
    spec.type = type;
    const auto controller = make_controller(spec, ControllerContext{});
    REQUIRE(has_batched_form(*controller));
    std::vector<PlantParameters> ps;
    std::vector<SimulationOptions> os;
    std::vector<SimulationResult> together;
    for (int i = 0; i < 11; ++i) {  // more than one batch of lanes
      ps.push_back(plant_number(i));
      os.push_back(SimulationOptions{});
      os.back().noise_key = {3, static_cast<std::uint64_t>(i)};
      together.push_back(simulate(scenario, ps.back(), *controller, os.back()));
    }
    // A plant whose run is not ok: it tolerates none.
    ps.back().force_limit_N = 100.0;
    together.back() = simulate(scenario, ps.back(), *controller, os.back());
    REQUIRE(together.back().status != RunStatus::kOk);
    record_delay_tolerances(together, ps, os, scenario, *controller, tolerance);
    CHECK(together.back().delay_tolerance_ms == -scenario.dt_s * 1e3);
    for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
      INFO(type << " plant " << i << ": " << to_string(together[i].status) << " " << together[i].message);
      std::vector<SimulationResult> alone = {simulate(scenario, ps[i], *controller, os[i])};
      record_delay_tolerances(alone, std::span<const PlantParameters>(&ps[i], 1), std::span<const SimulationOptions>(&os[i], 1),
                              scenario, *controller, tolerance);
      CHECK(test::same_bits(alone[0].delay_tolerance_ms, together[i].delay_tolerance_ms));
      CHECK(together[i].delay_tolerance_ms >= 0.0);
    }
  }
}

TEST_CASE("delay tolerance in a study: [stability] keys, the same results for any thread count, tables and events") {
  const test::TempDir dir;
  const std::string base = test::small_study(dir, 3, 6.0);
  const auto study = (dir.path() / "s.toml").string();
  std::ofstream(study) << base << "[stability]\ndelay_tolerance = true\nmax_delay_ms = 20\n";
  const auto one = (dir.path() / "one.h5").string(), two = (dir.path() / "two.h5").string();
  REQUIRE(test::run_cli("run " + study + " --threads 1 --progress none --output " + one) == 0);
  REQUIRE(test::run_cli("run " + study + " --threads 2 --progress none --output " + two) == 0);
  const auto a = ResultsFile::read(one), b = ResultsFile::read(two);
  REQUIRE(a.has_delay_tolerance());
  const double cap_ms = DelayToleranceOptions{20.0}.cap_ticks(kDt_s) * kDt_s * 1e3;
  for (std::size_t c = 0; c < a.combinations.size(); ++c) {
    const auto& x = a.combinations[c].delay_tolerance_ms;
    const auto& y = b.combinations[c].delay_tolerance_ms;
    REQUIRE(x.size() == y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      CHECK(test::same_bits(x[i], y[i]));
      CHECK(x[i] >= 0.0);
      CHECK(x[i] <= cap_ms);
      CHECK(a.combinations[c].delay_tolerance_capped[i] == (x[i] == cap_ms ? 1 : 0));
      CHECK(a.combinations[c].margin_basis[i] != -1);
    }
  }
  // The replay of one run records the same tolerance as the campaign.
  const auto replay = dir.path() / "replay.json";
  REQUIRE(test::run_cli("simulate --study " + study + " --controller SMC --case 3 --motion quake --sample 2 --format json",
                        replay.string()) == 0);
  const auto json = nlohmann::json::parse(test::slurp(replay));
  const auto& smc3 = a.combinations[a.combination_index(1, 1, 0)];
  CHECK(json.at("delay_tolerance_ms").get<double>() == smc3.delay_tolerance_ms[2]);
  CHECK(json.at("margin_basis") == "non-smooth");
  // With its time histories too (a history replay of a campaign searches no tolerance; the command does).
  REQUIRE(test::run_cli("simulate --study " + study + " --controller SMC --case 3 --motion quake --sample 2 --format json "
                        "--history " + (dir.path() / "h.h5").string(),
                        replay.string()) == 0);
  CHECK(nlohmann::json::parse(test::slurp(replay)).at("delay_tolerance_ms").get<double>() == smc3.delay_tolerance_ms[2]);

  // Summary: a threshold and a ranking by it; a file without tolerances is refused, naming the key.
  const auto out = dir.path() / "t.json";
  REQUIRE(test::run_cli("summary " + one + " --threshold delay_tolerance_ms=5 --format json", out.string()) == 0);
  CHECK_THAT(test::slurp(out), Catch::Contains("delay_tolerance_ms"));
  REQUIRE(test::run_cli("summary " + one + " --rank delay_tolerance_ms --format json", out.string()) == 0);
  const auto plain = (dir.path() / "plain.toml").string();
  std::ofstream(plain) << base;
  const auto none = (dir.path() / "none.h5").string();
  REQUIRE(test::run_cli("run " + plain + " --progress none --output " + none) == 0);
  CHECK_FALSE(ResultsFile::read(none).has_delay_tolerance());
  CHECK(test::run_cli("summary " + none + " --threshold delay_tolerance_ms=5") != 0);
  CHECK(test::run_cli("summary " + none + " --rank delay_tolerance_ms") != 0);

  // The failure event: its margin is the tolerance less the threshold.
  std::string why;
  const auto event = parse_failure_event("delay_tolerance_ms < 5", &why);
  REQUIRE(event);
  RunRecord r;
  r.delay_tolerance_ms = 7.5;
  CHECK(event->margin(r) == Approx(2.5));
  r.delay_tolerance_ms = -kDt_s * 1e3;  // not ok without added delay
  CHECK(event->margin(r) < 0.0);
  CHECK_FALSE(parse_failure_event("delay_tolerance_ms > 5", &why));

  // Bad keys: named, with what was expected.
  const auto refused = [&](const std::string& table, const std::string& fragment) {
    try {
      (void)Study::from_text(base + table, "bad.toml", dir.path());
      FAIL("accepted: " << table);
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(fragment));
    }
  };
  refused("[stability]\ndelay_tolerance = 1\n", "stability.delay_tolerance");
  refused("[stability]\nmax_delay_ms = 0\n", "stability.max_delay_ms");
  refused("[stability]\nmax_delay_ms = 900\n", "expected > 0 and <= 500 ms");
  refused("[stability]\ndelay_tolerances = true\n", "delay_tolerances");
}

TEST_CASE("a [reliability] study whose failure event needs margins the analysis refuses is refused before any run") {
  // A blocks controller sampling every 4 ticks: its one-tick map is not time-invariant, so the
  // analysis refuses it and 'unstable' would count every run as failed.
  const test::TempDir dir;
  std::string text = test::small_study(dir, 2, 6.0);
  const std::string both = "[controllers.PI-P]\ntype = \"pi-p\"\n[controllers.SMC]\ntype = \"smc\"\n";
  text.replace(text.find(both), both.size(),
               "[controllers.SLOW]\ntype = \"blocks\"\noutput = \"y\"\n[[controllers.SLOW.block]]\nname = \"y\"\n"
               "type = \"transfer-function\"\ndomain = \"z\"\nnum = [1.0]\nden = [1.0]\nts = 0.0009765625\ninput = \"x_d\"\n");
  const auto study = dir.path() / "slow.toml";
  std::ofstream(study) << text << "[reliability]\nfailure = [\"unstable\"]\nmethod = \"monte-carlo\"\nsamples = 4\n";
  const auto out = dir.path() / "rel.h5";
  const auto err = dir.path() / "err.txt";
  const int status = std::system((std::string(RTHS_EXECUTABLE) + " reliability " + study.string() + " --progress none --output " +
                                  out.string() + " 2>" + err.string() + " >/dev/null")
                                     .c_str());
  CHECK(WEXITSTATUS(status) == 2);
  const std::string message = test::slurp(err);
  CHECK_THAT(message, Catch::Contains("controller 'SLOW'") && Catch::Contains("samples every 4 ticks"));
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK_FALSE(std::filesystem::exists(out.string() + ".journal"));
  // "not-ok" reads the margins only where they are: the same study runs.
  std::ofstream(study) << text << "[reliability]\nfailure = [\"not-ok\"]\nmethod = \"monte-carlo\"\nsamples = 4\n";
  CHECK(test::run_cli("reliability " + study.string() + " --progress none --output " + out.string()) == 0);
}

TEST_CASE("each built-in controller's runs record the margin basis that rths controllers declares for its type") {
  for (const char* type : {"pi-p", "smc", "amb", "nsmc", "asmc"}) {
    ControllerSpec spec;
    spec.type = type;
    const auto controller = make_controller(spec, ControllerContext{});
    const ControllerType* declared = find_controller_type(type);
    REQUIRE(declared);
    for (int k = 1; k <= 4; ++k) {
      INFO(type << " case " << k);
      RunRecord r;
      record_stability_margins(StructureCase::benchmark(k), kDt_s, plant_number(k), *controller, Fidelity::kExact, r);
      CHECK(margin_basis_text(r.margin_basis) == margin_basis_text(declared->margin_basis));
    }
  }
  CHECK(margin_basis_text(margin_basis::kNonSmooth | margin_basis::kLinearised | margin_basis::kFrozen) == "non-smooth+frozen");
  CHECK(margin_basis_text(margin_basis::kUnknown) == "unknown");
}
