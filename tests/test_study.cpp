#include <catch2/catch.hpp>

#include <fstream>

#include "rths/error.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/io/results_file.hpp"
#include "rths/study/study.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

const char* kMinimal = R"(name = "t"
samples = 3
[controllers.A]
type = "pi-p"
)";

/// Parses `text` (its files in `dir`); expects InputError whose message contains every fragment.
void expect_error_in(const std::filesystem::path& dir, const std::string& text,
                     std::initializer_list<const char*> fragments) {
  try {
    Study::from_text(text, "s.toml", dir);
    FAIL("expected an error for:\n" << text);
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* f : fragments) {
      INFO("message: " << m);
      CHECK(m.find(f) != std::string::npos);
    }
  }
}

void expect_error(const std::string& text, std::initializer_list<const char*> fragments) {
  expect_error_in({}, text, fragments);
}

}  // namespace

TEST_CASE("a minimal study gets the documented defaults") {
  const Study s = Study::from_text(kMinimal, "s.toml");
  CHECK(s.name == "t");
  CHECK(s.seed == 1);
  CHECK(s.num_samples() == 4);
  CHECK(s.nominal_sample);
  CHECK(s.method == SamplingMethod::kMonteCarlo);
  REQUIRE(s.cases.size() == 4);
  REQUIRE(s.motions.size() == 1);
  CHECK(s.motions[0].label == "el-centro");
  CHECK(s.motions[0].intensity == 0.4);
  CHECK(s.fidelity == Fidelity::kExact);
  CHECK(s.output == "t.h5");
  REQUIRE(s.parameters.size() == 4);
  CHECK(s.parameters[0].distribution.kind == Distribution::Kind::kNormal);
  CHECK(s.parameters[0].distribution.std == 1.3);
  CHECK(s.parameters[3].distribution.mean == 1.19e6);
  CHECK(s.histories.keep == HistoryPolicy::Keep::kNone);
}

TEST_CASE("a full study: controllers in file order, per-entry overrides, motions with intensities") {
  const Study s = Study::from_text(R"(name = "full"
seed = 9
samples = 10
method = "sobol"
cases = [2, 4]
motions = ["kobe", { name = "chirp", intensity = 0.2 }]
fidelity = "simulink"
[parameters.a3]
distribution = "truncated-normal"
mean = 3.3
std = 1.3
lower = 0.5
upper = 8
[parameters.ke]
distribution = "fixed"
value = 1.2e6
[controllers.Zeta]
type = "smc"
plant_gain = 1.0
tracking_signal = "estimate"
lambda = 150
boundary_layer = false
[controllers.Alpha]
type = "pi-p"
kp = 2.5
fidelity = "exact"
[histories]
keep = "worst"
count = 2
criterion = "J3"
)", "s.toml");
  REQUIRE(s.controllers.size() == 2);
  CHECK(s.controllers[0].label == "Zeta");  // file order, not alphabetical
  CHECK(s.controllers[0].plant_gain == 1.0);
  CHECK(s.controllers[0].tracking_signal == TrackingSignal::kEstimate);
  const auto smc = make_controller(s.controllers[0].spec, {kDt_s, {}});
  CHECK(dynamic_cast<const SmcController&>(*smc).options().lambda_per_s == 150.0);
  CHECK_FALSE(dynamic_cast<const SmcController&>(*smc).options().boundary_layer);
  const auto pip = make_controller(s.controllers[1].spec, {kDt_s, {}});
  CHECK(dynamic_cast<const PiPController&>(*pip).options().kp == 2.5);
  CHECK(s.controllers[1].fidelity == Fidelity::kExact);
  CHECK(s.motions[1].intensity == 0.2);
  CHECK(s.motions[0].intensity == 0.4);
  CHECK(s.parameters[0].distribution.kind == Distribution::Kind::kTruncatedNormal);
  CHECK(s.parameters[3].distribution.value == 1.2e6);
  CHECK(s.histories.criterion == 2);
  CHECK(s.method == SamplingMethod::kSobol);
}

TEST_CASE("study errors name the key and the line") {
  expect_error("colour = 1\n" + std::string(kMinimal), {"s.toml:1", "colour", "unknown key"});
  expect_error(std::string(kMinimal) + "colour = 1\n", {"s.toml:5", "controller 'A'", "unknown parameter 'colour'"});
  expect_error("name = \"t\"\nsamples = -2\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "samples", "non-negative"});
  expect_error("name = \"t\"\nmethod = \"grid\"\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "method", "grid"});
  expect_error("name = \"t\"\n[controllers.A]\ntype = \"lqr\"\n",
               {"s.toml:3", "controllers.A.type", "lqr", "a plug-in goes under its own key: plugin = \"path/to/plugin.so\""});
  expect_error("name = \"t\"\n[controllers.A]\nplugin = \"libnone.so\"\n",
               {"s.toml:3", "key 'controllers.A.plugin'", "plug-in 'libnone.so' not found: looked for ", "/libnone.so, ",
                "/plugins/libnone.so"});
  expect_error("name = \"t\"\n[controllers.A]\ntype = \"pi-p\"\nlambda = 3\n", {"s.toml:4", "controller 'A'", "unknown parameter 'lambda'"});
  expect_error("name = \"t\"\ncases = [1, 7]\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "cases", "7"});
  expect_error("name = \"t\"\nmotions = [\"loma\"]\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "motions", "loma"});
  expect_error(std::string(kMinimal) + "[parameters.a3]\ndistribution = \"normal\"\nmean = 3.3\nstd = 0\n",
               {"parameters.a3", "std = 0 must be > 0"});
  expect_error(std::string(kMinimal) + "[parameters.ke]\ndistribution = \"uniform\"\nlower = 2e6\nupper = 1e6\n",
               {"parameters.ke", "inverted"});
  expect_error(std::string(kMinimal) + "[parameters.beta1]\ndistribution = \"weibull\"\n", {"s.toml:6", "weibull"});
  expect_error(std::string(kMinimal) + "[parameters.beta1]\ndistribution = \"normal\"\nmean = 1\n", {"needs key 'std'"});
  expect_error(std::string(kMinimal) + "[parameters.gain]\ndistribution = \"fixed\"\nvalue = 1\n", {"parameters.gain", "unknown key"});
  expect_error("name = \"t\"\n[controllers.A]\ntype = \"pi-p\"\ntracking_signal = \"estimate\"\n", {"s.toml:4", "estimate"});
  expect_error("name = \"t\"\n[controllers.A]\ntype = \"smc\"\neta = \"big\"\n", {"s.toml:4", "parameter 'eta'", "number"});
  expect_error("name = \"t\"\n[controllers.A]\ntype = \"smc\"\nlambda = -1\n", {"lambda"});
  expect_error("samples = 3\n[controllers.A]\ntype = \"pi-p\"\n", {"name"});
  expect_error("name = \"t\"\nsamples = 3\n", {"controllers", "required"});
  expect_error("name = \"t\"\nsamples = 0\nnominal_sample = false\n[controllers.A]\ntype = \"pi-p\"\n", {"no samples"});
  expect_error(std::string(kMinimal) + "[histories]\nkeep = \"all\"\n", {"histories.keep"});
  expect_error(std::string(kMinimal) + "[histories]\nkeep = \"worst\"\ncriterion = \"J10\"\n", {"histories.criterion"});
  expect_error("name = \"t\"\nmotions = [\"kobe\", \"kobe\"]\n[controllers.A]\ntype = \"pi-p\"\n", {"twice"});
  expect_error("name = \"t\"\nsamples = = 3\n", {"s.toml", "not valid TOML"});
  expect_error("name = \"t/x\"\n[controllers.A]\ntype = \"pi-p\"\n", {"name"});
}

TEST_CASE("a study's motion file is read with the study: its errors at the study's line, its header a warning") {
  test::TempDir dir;
  const auto study = [](const std::string& motion) {
    return "name = \"t\"\nsamples = 1\nmotions = [\"" + motion + "\"]\n[controllers.A]\ntype = \"pi-p\"\n";
  };
  // A header line: accepted, and said once as the study's note at the line that named the file
  // (a note, not a warning: results files do not keep it).
  std::ofstream(dir.path() / "quake.csv") << "time,accel\n0,0\n0.01,1\n";
  const Study ok = Study::from_text(study("quake.csv"), "s.toml", dir.path());
  CHECK(ok.warnings.empty());
  REQUIRE(ok.notes.size() == 1);
  CHECK_THAT(ok.notes[0], Catch::StartsWith("s.toml:3: motion file '") &&
                              Catch::EndsWith("skipped header line 1: 'time,accel'"));
  // Decimal commas: the study's line, the file's line and the cause.
  std::ofstream(dir.path() / "comma.csv") << "time;accel\n0,00;0,00\n0,01;1,5\n";
  expect_error_in(dir.path(), study("comma.csv"), {"s.toml:3", "key 'motions'", "comma.csv', line 2", "decimal commas"});
  // A missing file: the path looked for, resolved against the study's folder.
  const std::string looked_for = (dir.path() / "data" / "elcentro.csv").string();
  expect_error_in(dir.path(), study("data/elcentro.csv"),
                  {"s.toml:3", "motion file 'data/elcentro.csv' not found", looked_for.c_str(), "relative to the study's folder"});
}

TEST_CASE("the study hash changes with any edit") {
  const Study a = Study::from_text(kMinimal, "s.toml");
  const Study b = Study::from_text(std::string(kMinimal) + "# comment\n", "s.toml");
  CHECK(a.hash().size() == 16);
  CHECK(a.hash() != b.hash());
  CHECK(a.hash() == Study::from_text(kMinimal, "other.toml").hash());
}

TEST_CASE("the shipped studies parse") {
  for (const char* f : {"quickstart.toml", "paper-table5.toml", "robustness-full.toml"}) {
    INFO(f);
    const Study s = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / f);
    CHECK(s.controllers.size() == 2);
  }
  const Study q = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / "quickstart.toml");
  CHECK(q.num_samples() == 64);
  const Study full = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / "robustness-full.toml");
  CHECK(full.num_samples() * full.controllers.size() * full.cases.size() * full.motions.size() == 32000);
  const Study p5 = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / "paper-table5.toml");
  CHECK(p5.num_samples() == 6);
  CHECK(p5.fidelity == Fidelity::kSimulink);
  CHECK(p5.controllers[1].plant_gain == 1.0);
  CHECK(p5.controllers[1].tracking_signal == TrackingSignal::kEstimate);
}

TEST_CASE("checks after parsing name the file, the line and the key") {
  expect_error("name = \"t\"\nsamples = 1\nmethod = \"saltelli\"\n[controllers.A]\ntype = \"pi-p\"\n",
               {"s.toml:2", "samples", "base size"});
  expect_error("name = \"t\"\nmethod = \"saltelli\"\nsamples = 4\n[parameters.a3]\ndistribution = \"fixed\"\nvalue = 3\n"
               "[parameters.beta1]\ndistribution = \"fixed\"\nvalue = 425\n[parameters.beta2]\ndistribution = "
               "\"fixed\"\nvalue = 1e5\n[parameters.ke]\ndistribution = \"fixed\"\nvalue = 1e6\n[controllers.A]\ntype = \"pi-p\"\n",
               {"s.toml:2", "method", "varying"});
  expect_error("name = \"t\"\nsamples = 0\nnominal_sample = false\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "samples"});
  expect_error("samples = 3\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:1", "name", "required"});
  expect_error("name = \"t\"\nsamples = 3\n", {"s.toml:1", "controllers", "required"});
  expect_error("name = \"t\"\nnominal_sample = false\nsamples = 2\n[histories]\nkeep = \"nominal\"\n[controllers.A]\ntype = \"pi-p\"\n",
               {"s.toml:5", "histories.keep"});
  expect_error("name = \"t\"\nmotions = [\"kobe\",\n  \"kobe\"]\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:3", "twice"});
  expect_error("name = \"t\"\ntracking_signal = \"estimate\"\n[controllers.A]\ntype = \"pi-p\"\n",
               {"s.toml:2", "tracking_signal", "controller 'A'"});
}

TEST_CASE("case labels map to distinct results groups: digits get the case prefix, whatever their length") {
  CHECK(case_group_name("1") == "case1");
  CHECK(case_group_name("10") == "case10");
  CHECK(case_group_name("stiff-frame") == "stiff-frame");
  CHECK(case_group_name("case1") == "case1");
  rths::test::TempDir dir;
  const std::string json = R"({"mass_kg": [1000, 1000, 1000], "stiffness_N_per_m": [[2e6, -1e6, 0], [-1e6, 2e6, -1e6], [0, -1e6, 1e6]], "modal_damping_ratios": [0.02, 0.02, 0.02]})";
  dir.file("case1.json", json);
  dir.file("10.json", json);
  expect_error_in(dir.path(), "name = \"t\"\ncases = [1, \"case1.json\"]\n[controllers.A]\ntype = \"pi-p\"\n", {"s.toml:2", "twice"});
  const Study s = Study::from_text("name = \"t\"\ncases = [1, \"10.json\"]\n[controllers.A]\ntype = \"pi-p\"\n", "s.toml",
                                   dir.path());
  REQUIRE(s.cases.size() == 2);
  CHECK(s.cases[1].label == "10");
  CHECK(case_group_name(s.cases[1].label) == "case10");
}

TEST_CASE("arrays nested thousands deep are refused before the TOML parser recurses into them") {
  const std::string base = "name = \"deep\"\nseed = 1\nsamples = 2\ncases = [1]\nmotions = [\"el-centro\"]\n"
                           "[controllers.PI-P]\ntype = \"pi-p\"\n";
  CHECK_THROWS_WITH(Study::from_text(base + "x = " + std::string(5000, '[') + "\n", "deep.toml"),
                    Catch::Contains("deep.toml:8: arrays or inline tables nested more than 64 deep"));
  // Brackets inside strings and comments are text, not nesting.
  CHECK_THROWS_WITH(Study::from_text(base + "note = \"" + std::string(200, '[') + "\"  # " + std::string(200, '{') + "\n",
                                     "deep.toml"),
                    Catch::Contains("unknown key") || Catch::Contains("note"));
}
