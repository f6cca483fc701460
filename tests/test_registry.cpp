// The controller registry and the parameter schemas: one registration makes a type known to the
// study reader and its messages; the schema is the one place for names, defaults, bounds and
// units, and the docs table is generated from it.
#include <catch2/catch.hpp>

#include <atomic>
#include <fstream>
#include <thread>
#include <sstream>
#include <fmt/core.h>

#include "rths/control/controller_factory.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/amb_controller.hpp"
#include "rths/control/asmc_controller.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/error.hpp"
#include "rths/study/study.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

/// A controller type for the tests: y_gc = gain · x_d, with a file parameter (its content unused).
class GainController final : public Controller {
 public:
  struct Options {
    double gain = 0.5;
    std::string table;
  };
  explicit GainController(double gain) : gain_(gain) {}
  std::string name() const override { return "test-gain"; }
  double evaluate(const ControllerInputs& in, std::span<const double>, std::span<const double>,
                  std::span<double>) const override {
    return gain_ * in.x_d_m;
  }

 private:
  double gain_;
};

/// Registers "test-gain" once for the whole test program.
void register_test_type() {
  static const bool done = [] {
    ParameterSchema schema("test-gain");
    schema.add({"gain", ParameterKind::kNumber, 0.5, ParameterBounds::between(0.0, 2.0), {}, "1", "command gain"});
    schema.add({"table", ParameterKind::kPath, std::string(), {}, {}, "", "a data file"});
    register_controller_type({"test-gain", "y_gc = gain x_d (tests only)", schema,
                              [schema](const ControllerContext&, const ControllerParameters& p) {
                                schema.check_known(p);
                                (void)p.text("table", "");
                                return std::make_shared<GainController>(p.number("gain", 0.5, ParameterBounds::between(0.0, 2.0)));
                              },
                              {}});
    return true;
  }();
  (void)done;
}

using rths::test::slurp;

std::string error_of(const std::string& text, const std::filesystem::path& dir = {}) {
  try {
    Study::from_text(text, "s.toml", dir);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an error for:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("the built-in types are registered once and found by name") {
  CHECK(find_controller_type("pi-p") != nullptr);
  CHECK(find_controller_type("smc") != nullptr);
  CHECK(find_controller_type("lqr") == nullptr);
  CHECK_THAT(controller_type_list(), Catch::StartsWith("pi-p, smc"));
  CHECK_THROWS_AS(register_controller_type(PiPController::type()), std::logic_error);
}

TEST_CASE("one registration makes a type known to the study reader and to its messages") {
  register_test_type();
  test::TempDir dir;
  dir.file("table.txt", "1 2 3\n");
  const Study s = Study::from_text("name = \"t\"\n[controllers.G]\ntype = \"test-gain\"\ngain = 1.5\ntable = \"table.txt\"\n",
                                   "s.toml", dir.path());
  REQUIRE(s.controllers.size() == 1);
  REQUIRE(s.controllers[0].controller != nullptr);
  CHECK(s.controllers[0].controller->name() == "test-gain");
  // The path parameter is resolved against the study's folder.
  CHECK(s.controllers[0].spec.parameters.text("table", "") == (dir.path() / "table.txt").string());
  // Unknown types list every registered one, the new one included.
  CHECK_THAT(error_of("name = \"t\"\n[controllers.A]\ntype = \"lqr\"\n"), Catch::Contains("test-gain"));
  // The schema's bounds apply, with file, line and key.
  CHECK_THAT(error_of("name = \"t\"\n[controllers.G]\ntype = \"test-gain\"\ngain = 3\n"),
             Catch::Contains("s.toml:4") && Catch::Contains("parameter 'gain'") && Catch::Contains("<= 2"));
  CHECK_THAT(error_of("name = \"t\"\n[controllers.G]\ntype = \"test-gain\"\ngian = 1\n"),
             Catch::Contains("s.toml:4") && Catch::Contains("unknown parameter 'gian'") &&
                 Catch::Contains("takes gain, table"));
}

TEST_CASE("a file a controller parameter names is part of the study's identity") {
  register_test_type();
  test::TempDir dir;
  const std::string text = "name = \"t\"\n[controllers.G]\ntype = \"test-gain\"\ntable = \"table.txt\"\n";
  dir.file("table.txt", "1 2 3\n");
  const std::string before = Study::from_text(text, "s.toml", dir.path()).hash();
  CHECK(Study::from_text(text, "s.toml", dir.path()).hash() == before);  // stable
  dir.file("table.txt", "1 2 4\n");
  CHECK(Study::from_text(text, "s.toml", dir.path()).hash() != before);
  std::filesystem::remove(dir.path() / "table.txt");
  CHECK_THAT(error_of(text, dir.path()), Catch::Contains("table.txt"));
}

TEST_CASE("case and motion files are part of the study's identity, and a study without files hashes its text") {
  test::TempDir dir;
  dir.file("quake.csv", "time_s,accel\n0,0\n0.01,0.1\n0.02,0\n");
  const std::string text = "name = \"t\"\nmotions = [\"quake.csv\"]\n[controllers.A]\ntype = \"pi-p\"\n";
  const std::string before = Study::from_text(text, "s.toml", dir.path()).hash();
  dir.file("quake.csv", "time_s,accel\n0,0\n0.01,0.2\n0.02,0\n");
  CHECK(Study::from_text(text, "s.toml", dir.path()).hash() != before);
  const Study plain = Study::from_text("name = \"t\"\n[controllers.A]\ntype = \"pi-p\"\n", "s.toml");
  CHECK(plain.hash() == fmt::format("{:016x}", stable_hash(plain.text)));  // unchanged from rths 0.1
}

TEST_CASE("types registered while other threads look types up are found, and lookups never see a torn list") {
  // A reader iterating the registry while a writer appends to it was a data race (the lookup
  // iterated the deque without the lock): under the sanitizers it crashed or read freed memory.
  constexpr int kTypes = 3000;
  std::atomic<int> registered{0};
  std::atomic<bool> done{false};
  std::atomic<long> lookups{0}, misses_after_registration{0};
  std::thread reader([&] {
    while (!done.load()) {
      const int n = registered.load();
      if (n > 0) {
        const std::string name = "test-concurrent-" + std::to_string(n - 1);
        if (find_controller_type(name) == nullptr) misses_after_registration.fetch_add(1);
      }
      const auto all = controller_types();
      if (all.size() < 2 || all[0]->name != "pi-p") misses_after_registration.fetch_add(1);
      (void)controller_type_list();
      lookups.fetch_add(1);
    }
  });
  ParameterSchema schema("test-concurrent");
  for (int i = 0; i < kTypes; ++i) {
    register_controller_type({"test-concurrent-" + std::to_string(i), "tests only", schema,
                              [](const ControllerContext&, const ControllerParameters&) -> std::shared_ptr<Controller> {
                                return nullptr;
                              },
                              {}});
    registered.store(i + 1);
    // Wait on the reader's progress, not on time, every few hundred registrations.
    if (i % 500 == 0) {
      const long seen = lookups.load();
      while (lookups.load() == seen) std::this_thread::yield();
    }
  }
  done.store(true);
  reader.join();
  CHECK(misses_after_registration.load() == 0);
  CHECK(lookups.load() > 0);
  CHECK(controller_types().size() >= static_cast<std::size_t>(kTypes) + 2);
  for (int i = 0; i < kTypes; i += 97) CHECK(find_controller_type("test-concurrent-" + std::to_string(i)) != nullptr);
}

TEST_CASE("every declared parameter is documented, and its default lies in its range") {
  for (const auto* t : controller_types()) {
    const ControllerType& type = *t;
    INFO("type " << type.name);
    CHECK_FALSE(type.summary.empty());
    for (const auto& p : type.parameters.parameters()) {
      INFO("parameter " << p.name);
      CHECK_FALSE(p.description.empty());
      CHECK(p.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos);
      if (p.kind == ParameterKind::kNumber) {
        CHECK_FALSE(p.unit.empty());
        std::string why;
        CHECK(check_number_parameter(type.name, p, std::get<double>(p.default_value), &why));
      }
    }
  }
  std::string why;
  CHECK(PiPController::Options{}.IsValid(&why));
  CHECK(SmcController::Options{}.IsValid(&why));
}

TEST_CASE("the parameter tables in docs/study-format.md are the registry's") {
  const std::string doc = slurp(std::filesystem::path(RTHS_SOURCE_DIR) / "docs" / "study-format.md");
  const std::string begin = "<!-- begin: rths controllers --format markdown -->\n";
  const std::string end = "<!-- end: rths controllers --format markdown -->";
  const auto a = doc.find(begin), b = doc.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  const std::string block = doc.substr(a + begin.size(), b - a - begin.size());
  std::string expected;
  for (const auto* t : controller_types()) {
    if (t->name.rfind("test-", 0) == 0) continue;  // registered by these tests
    expected += "### `type = \"" + t->name + "\"`\n\n" + t->summary + ".\n\nStability margins: " +
                margin_basis_text(t->margin_basis) + " (docs/model.md §13).\n\n" + t->parameters.markdown() + "\n";
  }
  // blocks is an ordinary entry, with its parameters (output, block) in the same table.
  CHECK_THAT(expected, Catch::Contains("### `type = \"blocks\"`") && Catch::Contains("| `block` | block tables |"));
  INFO("regenerate with: build/rths controllers --format markdown");
  CHECK(block == expected);
}

TEST_CASE("a parameter has one name in studies, --param, Options checks and messages") {
  // SMC's lambda: the study key, the message of a bad study value and of a bad Options field agree.
  SmcController::Options o;
  o.lambda_per_s = -1.0;
  std::string why;
  REQUIRE_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("'lambda' = -1 1/s, expected > 0"));
  ControllerParameters given("controller 'S' (smc)");
  given.set("lambda", -1.0, "s.toml:7");
  ControllerSpec spec{"smc", {}, given};
  CHECK_THROWS_WITH(make_controller(spec, ControllerContext{}),
                    Catch::Contains("s.toml:7") && Catch::Contains("parameter 'lambda'") && Catch::Contains("> 0"));
  // Every key of the schema is read into Options: a non-default value changes the field.
  ControllerParameters pip("controller 'P' (pi-p)");
  pip.set("lead_a0", 1000.0, "--param lead_a0");
  pip.set("converter_range", 2.0, "--param converter_range");
  const auto options = PiPController::schema().read(pip);
  CHECK(options.lead_a0_per_s == 1000.0);
  CHECK(options.converters.range == 2.0);
  CHECK(options.kp == PiPController::Options{}.kp);
}

namespace {

struct ToyOptions {
  double gain = 1.0;
  long long order = 2;
  bool on = true;
  std::string mode = "fast";
  std::string table;
};

}  // namespace

TEST_CASE("an OptionsSchema reads every kind into its field and checks numbers and integers alike") {
  const auto schema = OptionsSchema<ToyOptions>("toy")
                          .number("gain", &ToyOptions::gain, ParameterBounds::positive(), "1", "gain")
                          .integer("order", &ToyOptions::order, ParameterBounds::between(1, 4), "1", "order")
                          .flag("on", &ToyOptions::on, "switch")
                          .text("mode", &ToyOptions::mode, {"fast", "slow"}, "mode")
                          .path("table", &ToyOptions::table, "a file");
  ControllerParameters given("controller 'T' (toy)");
  given.set("gain", 2.5, "t.toml:3");
  given.set("order", 3LL, "t.toml:4");
  given.set("on", false, "t.toml:5");
  given.set("mode", std::string("slow"), "t.toml:6");
  given.set("table", std::string("/data/t.mat"), "t.toml:7");
  const ToyOptions o = schema.read(given);
  CHECK(o.gain == 2.5);
  CHECK(o.order == 3);
  CHECK_FALSE(o.on);
  CHECK(o.mode == "slow");
  CHECK(o.table == "/data/t.mat");
  CHECK(schema.schema().find("table")->kind == ParameterKind::kPath);
  ToyOptions bad;
  bad.order = 9;
  std::string why;
  CHECK_FALSE(schema.IsValid(bad, &why));
  CHECK_THAT(why, Catch::Contains("'order' = 9, expected [1, 4]"));
  ControllerParameters wrong("controller 'T' (toy)");
  wrong.set("mode", std::string("medium"), "t.toml:8");
  CHECK_THROWS_WITH(schema.read(wrong), Catch::Contains("t.toml:8") && Catch::Contains("not one of fast, slow"));
}

TEST_CASE("the published controllers refuse bad parameters, naming the key and the range") {
  CHECK(find_controller_type("amb") != nullptr);
  CHECK(find_controller_type("nsmc") != nullptr);
  CHECK(find_controller_type("asmc") != nullptr);
  const std::string head = "name = \"t\"\n[controllers.A]\n";
  CHECK_THAT(error_of(head + "type = \"asmc\"\nk0 = 0\n"),
             Catch::Contains("s.toml:4") && Catch::Contains("'k0'") && Catch::Contains("> 0"));
  CHECK_THAT(error_of(head + "type = \"nsmc\"\nlambda1 = -2\n"),
             Catch::Contains("'lambda1'") && Catch::Contains("> 0"));
  CHECK_THAT(error_of(head + "type = \"asmc\"\ntheta0 = -0.1\n"), Catch::Contains("'theta0'") && Catch::Contains(">= 0"));
  CHECK_THAT(error_of(head + "type = \"amb\"\nfilter_cutoff = 3000\n"),
             Catch::Contains("filter_cutoff") && Catch::Contains("2048"));
  CHECK_THAT(error_of(head + "type = \"amb\"\nlog10_gamma1 = 400\n"),
             Catch::Contains("log10_gamma") && Catch::Contains("[-300, 300]"));
  // A key of another type is unknown, and the message lists the type's own.
  CHECK_THAT(error_of(head + "type = \"amb\"\nlambda = 100\n"), Catch::Contains("lambda") && Catch::Contains("log10_gamma0"));
  // The defaults are the authors' values.
  const AmbController::Options amb;
  CHECK(amb.log10_gamma0 == 8.4);
  CHECK(amb.filter_cutoff_Hz == 20.0);
  const AsmcController::Options asmc;
  CHECK(asmc.theta0_per_s == 10.0);
  CHECK(asmc.k0 == 1e6);
  CHECK(asmc.z1_per_s2 == 1600.0);
  CHECK(asmc.law.lambda1_per_s == 188.0);
}
