// The plant parameters' one declaration (rths/plant/plant_parameter_schema.hpp): it matches the
// model's defaults and the docs, the study reader and sampler follow it, optional parameters
// leave studies without them unchanged, and bad values are refused with the key named.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/study/study.hpp"

using namespace rths;

TEST_CASE("every declared plant parameter's nominal value is the model's default, and its field is its own") {
  const PlantParameters defaults;
  REQUIRE(plant_parameter_schema().size() >= 8);
  for (const auto& p : plant_parameter_schema()) {
    INFO("parameter " << p.name);
    CHECK(p.value_in(defaults) == p.nominal);
    CHECK_FALSE(p.unit.empty());
    CHECK_FALSE(p.description.empty());
    CHECK_FALSE(p.enters.empty());
    CHECK_FALSE(p.history_attribute.empty());
    CHECK(find_plant_parameter(p.name) == &p);
    PlantParameters changed;
    p.set_in(changed, p.nominal * 1.5 + 1.0);
    for (const auto& q : plant_parameter_schema()) {
      CHECK(q.value_in(changed) == (&q == &p ? p.nominal * 1.5 + 1.0 : q.nominal));
    }
  }
  // The benchmark's four come first, in the order of every results file.
  const auto& s = plant_parameter_schema();
  CHECK((s[0].name == "a3" && s[1].name == "beta1" && s[2].name == "beta2" && s[3].name == "ke"));
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(s[i].in_benchmark() == (i < 4));
  CHECK(find_plant_parameter("xyz") == nullptr);
  std::string why;
  CHECK_FALSE(find_plant_parameter("me")->IsValidValue(0.0, &why));
  CHECK_THAT(why, Catch::Contains("'me'") && Catch::Contains("> 0"));
  CHECK(find_plant_parameter("a3")->IsValidValue(-1.0, &why));  // the benchmark does not truncate a3
  CHECK_FALSE(find_plant_parameter("a3")->IsValidValue(std::nan(""), &why));
}

TEST_CASE("the plant parameter table in docs/study-format.md is the schema's") {
  std::ifstream in(std::filesystem::path(RTHS_SOURCE_DIR) / "docs" / "study-format.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const std::string begin = "<!-- begin: rths parameters --format markdown -->\n";
  const auto a = text.find(begin), b = text.find("<!-- end: rths parameters --format markdown -->");
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  INFO("regenerate with: build/rths parameters --format markdown");
  CHECK(text.substr(a + begin.size(), b - a - begin.size()) == plant_parameters_markdown());
}

TEST_CASE("an optional plant parameter with a distribution is sampled after the four, which keep their values") {
  test::TempDir dir;
  const std::string base = test::small_study(dir, 6, 2.0);
  const Study plain = Study::from_text(base, "s.toml", dir.path());
  REQUIRE(plain.parameters.size() == 4);
  const Study with_me = Study::from_text(base + "[parameters.me]\ndistribution = \"uniform\"\nlower = 25.0\nupper = 35.0\n"
                                                "[parameters.zeta_e]\ndistribution = \"fixed\"\nvalue = 0.02\n",
                                         "s.toml", dir.path());
  REQUIRE(with_me.parameters.size() == 6);
  CHECK(with_me.parameters[4].name == "me");
  CHECK(with_me.parameters[4].unit == "kg");
  CHECK(with_me.parameters[5].name == "zeta_e");
  const Campaign a(plain), b(with_me);
  for (std::uint64_t i = 0; i < a.num_samples(); ++i) {
    INFO("sample " << i);
    const auto va = a.parameter_values(i), vb = b.parameter_values(i);
    REQUIRE(va.size() == 4);
    REQUIRE(vb.size() == 6);
    for (std::size_t k = 0; k < 4; ++k) CHECK(std::bit_cast<std::uint64_t>(va[k]) == std::bit_cast<std::uint64_t>(vb[k]));
    if (i == 0) {  // the nominal plant
      CHECK(vb[4] == 29.13);
      CHECK(vb[5] == 0.0097);
    } else {
      CHECK((vb[4] >= 25.0 && vb[4] <= 35.0));
      CHECK(vb[5] == 0.02);
      CHECK(b.plant(i).specimen_mass_kg == vb[4]);
      CHECK(b.plant(i).specimen_damping_ratio == 0.02);
    }
    CHECK(a.plant(i).specimen_mass_kg == 29.13);
  }
  CHECK(with_me.varying_parameters().size() == 5);
}

TEST_CASE("bad plant parameter tables are refused with the key named") {
  test::TempDir dir;
  const std::string base = test::small_study(dir, 2, 2.0);
  const auto error_of = [&](const std::string& extra) {
    try {
      Study::from_text(base + extra, "s.toml", dir.path());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of("[parameters.mass]\ndistribution = \"fixed\"\nvalue = 3.0\n"),
             Catch::Contains("parameters") && Catch::Contains("mass") && Catch::Contains("zeta_e"));
  CHECK_THAT(error_of("[parameters.me]\ndistribution = \"fixed\"\nvalue = -1.0\n"),
             Catch::Contains("s.toml:") && Catch::Contains("parameters.me") && Catch::Contains("> 0"));
  CHECK_THAT(error_of("[parameters.ke]\ndistribution = \"uniform\"\nlower = 0.0\nupper = 2e6\n"),
             Catch::Contains("parameters.ke") && Catch::Contains("> 0"));
}

TEST_CASE("rths simulate takes a flag per plant parameter and reports every parameter") {
  test::TempDir dir;
  const auto out = dir.path() / "one.json";
  const std::string cmd = std::string(RTHS_EXECUTABLE) + " simulate --controller pi-p --me 31.5 --a2 4.3e6 --ke 1.2e6 " +
                          "--format json > " + out.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string json = test::slurp(out);
  CHECK_THAT(json, Catch::Contains("\"me\": 31.5") && Catch::Contains("\"a2\": 4300000.0") &&
                       Catch::Contains("\"ke\": 1200000.0") && Catch::Contains("\"a3\": 3.3") &&
                       Catch::Contains("\"zeta_e\": 0.0097"));
  const auto err = dir.path() / "err.txt";
  CHECK(test::wait_exit(test::spawn({"simulate", "--controller", "pi-p", "--me", "0"}, {}, RLIM_INFINITY, err)) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("--me") && Catch::Contains("> 0"));
}
