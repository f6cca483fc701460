// Plants from a file (method = "file"): the rows become the samples, exactly; the parameters the
// file does not name stay nominal; `rths export` gives the file's values back bit for bit; the
// file is part of the study's identity; bad files are refused with FILE:LINE:COLUMN.
#include <catch2/catch.hpp>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fmt/core.h>
#include <fstream>
#include <sstream>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/study/study.hpp"

using Catch::Matchers::Contains;

namespace {

using rths::test::same_bits;

/// Digits that a careless parser (strtod with rounding trouble, a float) would not give back.
const char* kDesign =
    "a3, ke ,me\n"
    "3.141592653589793,1234567.8901234567,29.130000000000003\n"
    "\n"
    "2.718281828459045,1190000,30.5\n"
    "0.1,1.0000000000000002e6,28\n";

std::string study_text(const std::string& extra = "") {
  return "name = \"d\"\nmethod = \"file\"\ndesign = \"plants.csv\"\ncases = [1]\nmotions = [\"quake.csv\"]\n"
         "output = \"d.h5\"\n" + extra + "[controllers.PI-P]\ntype = \"pi-p\"\n";
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

double value(const rths::PlantParameters& p, const char* name) { return rths::find_plant_parameter(name)->value_in(p); }

double parse(std::string_view s) {
  double v = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

}  // namespace

TEST_CASE("a design file's rows are the study's samples, exactly, the other parameters nominal") {
  rths::test::TempDir dir;
  (void)rths::test::small_study(dir, 1, 2.0);  // writes quake.csv
  write(dir.path() / "plants.csv", kDesign);
  const rths::Study study = rths::Study::from_text(study_text(), "s.toml", dir.path());
  CHECK(study.method == rths::SamplingMethod::kFile);
  CHECK(study.num_samples() == 3);
  CHECK_FALSE(study.nominal_sample);
  std::vector<std::string> names;
  for (const auto& p : study.parameters) names.push_back(p.name);
  CHECK(names == std::vector<std::string>{"a3", "beta1", "beta2", "ke", "me"});  // the benchmark's four, then me
  CHECK(study.varying_parameters().empty());
  const rths::Campaign campaign(study);
  CHECK(same_bits(value(campaign.plant(0), "a3"), 3.141592653589793));
  CHECK(same_bits(value(campaign.plant(0), "ke"), 1234567.8901234567));
  CHECK(same_bits(value(campaign.plant(0), "me"), 29.130000000000003));
  CHECK(same_bits(value(campaign.plant(2), "ke"), 1.0000000000000002e6));
  CHECK(value(campaign.plant(1), "beta1") == rths::find_plant_parameter("beta1")->nominal);  // not in the file
  CHECK(value(campaign.plant(1), "beta2") == rths::find_plant_parameter("beta2")->nominal);

  // nominal_sample = false written out (the documented default) is the same study's samples.
  const rths::Study explicit_false = rths::Study::from_text(study_text("nominal_sample = false\n"), "s.toml", dir.path());
  CHECK(explicit_false.num_samples() == 3);
  CHECK_FALSE(explicit_false.nominal_sample);
  CHECK(same_bits(value(rths::Campaign(explicit_false).plant(0), "a3"), 3.141592653589793));

  // With the nominal sample, it comes first.
  const rths::Study with_nominal = rths::Study::from_text(study_text("nominal_sample = true\n"), "s.toml", dir.path());
  CHECK(with_nominal.num_samples() == 4);
  CHECK(value(rths::Campaign(with_nominal).plant(1), "a3") == 3.141592653589793);

  // The file is part of the identity.
  const std::string before = study.hash();
  write(dir.path() / "plants.csv", std::string(kDesign) + "3.3,1.19e6,29.13\n");
  CHECK(rths::Study::from_text(study_text(), "s.toml", dir.path()).hash() != before);
}

TEST_CASE("rths export of a design-file study gives the file's values back bit for bit") {
  rths::test::TempDir dir;
  (void)rths::test::small_study(dir, 1, 2.0);  // writes quake.csv
  write(dir.path() / "plants.csv", kDesign);
  write(dir.path() / "d.toml", study_text());
  const std::string exe = RTHS_EXECUTABLE;
  const std::string cd = "cd " + dir.path().string() + " && ";
  REQUIRE(std::system((cd + exe + " run d.toml --progress none 2>/dev/null").c_str()) == 0);
  REQUIRE(std::system((cd + exe + " export d.h5 -o runs.csv").c_str()) == 0);
  std::istringstream csv(rths::test::slurp(dir.path() / "runs.csv"));
  std::string header;
  std::getline(csv, header);
  CHECK_THAT(header, Contains("a3,beta1,beta2,ke,me,J1"));
  const std::vector<std::vector<std::string>> expected = {
      {"3.141592653589793", "1234567.8901234567", "29.130000000000003"},
      {"2.718281828459045", "1190000", "30.5"},
      {"0.1", "1.0000000000000002e6", "28"}};
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line); ++rows) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() > 8);
    const auto sample = static_cast<std::size_t>(std::stoul(cells[0]));
    REQUIRE(sample < expected.size());
    INFO(line);
    CHECK(same_bits(parse(cells[4]), parse(expected[sample][0])));  // a3
    CHECK(same_bits(parse(cells[7]), parse(expected[sample][1])));  // ke
    CHECK(same_bits(parse(cells[8]), parse(expected[sample][2])));  // me
  }
  CHECK(rows == 3);
}

TEST_CASE("bad design files and design keys are refused with the file, line and column") {
  rths::test::TempDir dir;
  (void)rths::test::small_study(dir, 1, 2.0);  // writes quake.csv
  const auto refuse = [&](const std::string& design, const std::string& message, const std::string& extra = "") {
    INFO(design);
    write(dir.path() / "plants.csv", design);
    CHECK_THROWS_WITH(rths::Study::from_text(study_text(extra), "s.toml", dir.path()), Contains(message));
  };
  const std::string file = (dir.path() / "plants.csv").string();
  refuse("a3,kee\n1,2\n", file + ":1:4: unknown column 'kee'; the header names plant parameters: a3");
  refuse("a3,a3\n1,2\n", file + ":1:4: column 'a3' appears twice");
  refuse("a3,ke\n1,1e6\n2\n", file + ":3:2: 1 cells, expected 2 (a3, ke)");
  refuse("a3,ke\n1,1e6,7\n", file + ":2:7: 3 cells, expected 2");
  refuse("a3,ke\n1,\n", file + ":2:3: missing value of ke");
  refuse("a3,ke\n1,stiff\n", file + ":2:3: ke: 'stiff' is not a finite number");
  refuse("a3,ke\n1,1e6x\n", "'1e6x' is not a finite number");
  refuse("a3,ke\n1,inf\n", "'inf' is not a finite number");
  refuse("a3,ke\n1,-1e6\n", file + ":2:3: plant parameter 'ke' = -1000000: expected a finite number > 0");
  refuse("a3,ke\n", "has a header but no rows");
  refuse("", "is empty: expected a header");
  refuse("a3\n1\n", "key 'samples': method = \"file\" has one sample per row", "samples = 3\n");
  write(dir.path() / "plants.csv", "a3\n1\n");
  CHECK_THROWS_WITH(rths::Study::from_text("name = \"d\"\nmethod = \"file\"\n[controllers.A]\ntype = \"pi-p\"\n", "s.toml",
                                           dir.path()),
                    Contains("key 'method': method = \"file\" needs design = \"plants.csv\""));
  CHECK_THROWS_WITH(rths::Study::from_text("name = \"d\"\ndesign = \"plants.csv\"\n[controllers.A]\ntype = \"pi-p\"\n",
                                           "s.toml", dir.path()),
                    Contains("key 'design': a design file needs method = \"file\""));
  CHECK_THROWS_WITH(rths::Study::from_text(study_text() + "[parameters.a3]\ndistribution = \"fixed\"\nvalue = 2.0\n",
                                           "s.toml", dir.path()),
                    Contains("key 'parameters': method = \"file\" takes the plants from its design file"));
  CHECK_THROWS_WITH(rths::Study::from_text(study_text().replace(study_text().find("plants.csv"), 10, "none.csv"),
                                           "s.toml", dir.path()),
                    Contains("none.csv' cannot be read"));
}
