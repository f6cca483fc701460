#include <catch2/catch.hpp>
#include <fstream>

#include "campaign_fixture.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/campaign/campaign_runner.hpp"

using namespace rths;

namespace {

ControllerSpec plugin(const std::string& path, std::initializer_list<std::pair<const char*, std::string>> params = {}) {
  ControllerSpec s;
  s.plugin = path;
  s.parameters = ControllerParameters("controller 'X'");
  for (const auto& [k, v] : params) s.parameters.set(k, v);
  return s;
}

const ControllerContext kContext{kDt_s, {}};

}  // namespace

TEST_CASE("broken plug-ins give clear errors") {
  CHECK_THROWS_WITH(make_controller(plugin(RTHS_PLUGIN_NO_SYMBOL), kContext),
                    Catch::Contains("not an rths controller plug-in") && Catch::Contains("rths_plugin_abi_version"));
  CHECK_THROWS_WITH(make_controller(plugin(RTHS_PLUGIN_WRONG_VERSION), kContext),
                    Catch::Contains("ABI version 2") && Catch::Contains("uses version 1") && Catch::Contains("rebuild"));
  test::TempDir dir;
  const auto text = dir.file("fake.so", "this is not ELF\n");
  CHECK_THROWS_WITH(make_controller(plugin(text.string()), kContext),
                    Catch::Contains("fake.so") && Catch::Contains("not a loadable shared library"));
  CHECK_THROWS_WITH(make_controller(plugin((dir.path() / "absent.so").string()), kContext),
                    Catch::Contains("absent.so") && Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(make_controller(plugin(RTHS_PLUGIN_FAULTY, {{"mode", "constructor"}}), kContext),
                    Catch::Contains("failed to build") && Catch::Contains("refusing to build"));
  CHECK_THROWS_WITH(make_controller(plugin(RTHS_PLUGIN_FAULTY, {{"mode", "sometimes"}}), kContext),
                    Catch::Contains("parameter 'mode'") && Catch::Contains("not one of"));
  CHECK_THROWS_WITH(make_controller(plugin(RTHS_PLUGIN_FAULTY, {{"colour", "red"}}), kContext),
                    Catch::Contains("unknown parameter 'colour'"));
  CHECK(make_controller(plugin(RTHS_PLUGIN_FAULTY), kContext)->name() == "faulty");
}

TEST_CASE("a plug-in that throws or returns NaN marks its runs, and the campaign goes on") {
  test::TempDir dir;
  const std::string extra = fmt::format(
      "[controllers.THROWS]\nplugin = \"{}\"\nmode = \"throw\"\n[controllers.NAN]\nplugin = \"{}\"\nmode = \"nan\"\n"
      "[controllers.GOOD]\nplugin = \"{}\"\n[controllers.ALLOC]\nplugin = \"{}\"\nmode = \"alloc\"\n",
      RTHS_PLUGIN_FAULTY, RTHS_PLUGIN_FAULTY, RTHS_PLUGIN_FAULTY, RTHS_PLUGIN_FAULTY);
  const Campaign campaign(Study::from_text(test::small_study(dir, 2, 6.0, extra), "small.toml", dir.path()));
  CampaignRunOptions o;
  o.output = dir.path() / "r.h5";
  o.progress = CampaignRunOptions::Progress::kNone;
  const auto s = run_campaign(campaign, o);
  CHECK(s.complete);
  const auto r = ResultsFile::read(dir.path() / "r.h5");
  REQUIRE(r.controllers == std::vector<std::string>{"PI-P", "SMC", "THROWS", "NAN", "GOOD", "ALLOC"});
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    for (std::uint64_t i = 0; i < r.num_samples; ++i) {
      CHECK(r.combinations[r.combination_index(0, k, 0)].status[i] == 0);
      CHECK(r.combinations[r.combination_index(4, k, 0)].status[i] == 0);
      const auto& thrown = r.combinations[r.combination_index(2, k, 0)];
      CHECK(thrown.status[i] == static_cast<std::int8_t>(RunStatus::kError));
      // The message names what failed: the controller's own code, and how.
      CHECK_THAT(thrown.message[i], Catch::StartsWith("controller 'faulty' threw: ") && Catch::Contains("failed on purpose"));
      const auto& alloc = r.combinations[r.combination_index(5, k, 0)];
      CHECK(alloc.status[i] == static_cast<std::int8_t>(RunStatus::kError));
      CHECK(alloc.message[i] == "controller 'faulty' ran out of memory");
      CHECK(thrown.stop_time_s[i] == Approx(0.5).margin(0.001));
      const auto& nan = r.combinations[r.combination_index(3, k, 0)];
      CHECK(nan.status[i] == static_cast<std::int8_t>(RunStatus::kDiverged));
      CHECK(std::isnan(nan.criteria[i * 9 + 1]));
    }
  }
}

TEST_CASE("a plug-in's batched form is used only when its lane layout is rths's") {
  const auto good = make_controller(plugin(RTHS_PLUGIN_BATCHED), kContext);
  CHECK(has_batched_form(*good));
  // Built for other lanes (another kBatchLanes or alignment): one run at a time, same results.
  const auto other = make_controller(plugin(RTHS_PLUGIN_BATCHED_WRONG_LAYOUT), kContext);
  CHECK_FALSE(has_batched_form(*other));
  const Scenario scenario = Scenario::make(StructureCase::benchmark(1), GroundMotion::benchmark("el-centro"), 0.4);
  SimulationOptions o;
  o.noise_key = {3, 4};
  const auto a = simulate(scenario, PlantParameters{}, *good, o);
  const auto b = simulate(scenario, PlantParameters{}, *other, o);
  const std::vector<PlantParameters> plants(3);
  const std::vector<SimulationOptions> options(3, o);
  const auto batch = simulate_batch(scenario, plants, *good, options);
  for (int j = 0; j < kNumCriteria; ++j) {
    CHECK(a.criteria[j] == b.criteria[j]);
    CHECK(batch[1].criteria[j] == a.criteria[j]);
  }
}
