#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "campaign_fixture.hpp"
#include "rths/error.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/io/results_file.hpp"
#include "rths/io/run_export.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/stats/summary.hpp"

using namespace rths;

namespace {

CampaignRunOptions quiet(const std::filesystem::path& out, int threads) {
  CampaignRunOptions o;
  o.output = out;
  o.threads = threads;
  o.progress = CampaignRunOptions::Progress::kNone;
  return o;
}

/// Bitwise equality of every per-run array.
void require_same_runs(const ResultsFile& a, const ResultsFile& b) {
  REQUIRE(a.combinations.size() == b.combinations.size());
  for (std::size_t c = 0; c < a.combinations.size(); ++c) {
    const auto& x = a.combinations[c];
    const auto& y = b.combinations[c];
    REQUIRE(x.status == y.status);
    REQUIRE(x.criteria.size() == y.criteria.size());
    REQUIRE(std::memcmp(x.criteria.data(), y.criteria.data(), x.criteria.size() * sizeof(double)) == 0);
    REQUIRE(std::memcmp(x.stop_time_s.data(), y.stop_time_s.data(), x.stop_time_s.size() * sizeof(double)) == 0);
    REQUIRE(x.message == y.message);
  }
  REQUIRE(a.sample_values == b.sample_values);
}

}  // namespace

TEST_CASE("campaign results are bitwise identical on 1 and 2 threads") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 7), "small.toml", dir.path()));
  REQUIRE(campaign.num_runs() == 8 * 2 * 2);  // 32 runs
  const auto s1 = run_campaign(campaign, quiet(dir.path() / "one.h5", 1));
  const auto s2 = run_campaign(campaign, quiet(dir.path() / "two.h5", 2));
  CHECK(s1.complete);
  CHECK(s2.complete);
  CHECK(s1.runs_done_now == 32);
  const auto a = ResultsFile::read(dir.path() / "one.h5");
  const auto b = ResultsFile::read(dir.path() / "two.h5");
  CHECK(a.complete);
  require_same_runs(a, b);
  CHECK_FALSE(std::filesystem::exists(journal_path(dir.path() / "one.h5")));
}

TEST_CASE("an interrupted campaign resumes to the uninterrupted results") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 7), "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "ref.h5", 2));
  auto o = quiet(dir.path() / "cut.h5", 2);
  o.batch_runs = 4;
  o.stop_after_runs = 10;
  const auto first = run_campaign(campaign, o);
  CHECK_FALSE(first.complete);
  CHECK(first.runs_done_now >= 10);
  CHECK(std::filesystem::exists(journal_path(dir.path() / "cut.h5")));
  o.stop_after_runs = 0;
  const auto second = run_campaign(campaign, o);
  CHECK(second.complete);
  CHECK(second.runs_already_done == first.runs_done_now);
  CHECK(second.runs_already_done + second.runs_done_now == 32);
  require_same_runs(ResultsFile::read(dir.path() / "ref.h5"), ResultsFile::read(dir.path() / "cut.h5"));
  // A third run finds nothing to do.
  const auto third = run_campaign(campaign, o);
  CHECK(third.runs_done_now == 0);
  CHECK(third.complete);
}

TEST_CASE("a torn journal tail is dropped and its runs redone") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 3), "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "ref.h5", 2));
  auto o = quiet(dir.path() / "torn.h5", 1);
  o.batch_runs = 2;
  o.stop_after_runs = 6;
  run_campaign(campaign, o);
  const auto j = journal_path(dir.path() / "torn.h5");
  const auto size = std::filesystem::file_size(j);
  std::filesystem::resize_file(j, size - 7);  // as if killed inside a write
  o.stop_after_runs = 0;
  const auto s = run_campaign(campaign, o);
  CHECK(s.complete);
  require_same_runs(ResultsFile::read(dir.path() / "ref.h5"), ResultsFile::read(dir.path() / "torn.h5"));
}

TEST_CASE("another study's results are never overwritten without --overwrite") {
  test::TempDir dir;
  const Campaign a(Study::from_text(test::small_study(dir, 1), "small.toml", dir.path()));
  const Campaign b(Study::from_text(test::small_study(dir, 2), "small.toml", dir.path()));
  run_campaign(a, quiet(dir.path() / "r.h5", 2));
  const auto before = std::filesystem::file_size(dir.path() / "r.h5");
  CHECK_THROWS_WITH(run_campaign(b, quiet(dir.path() / "r.h5", 2)), Catch::Contains("--overwrite"));
  CHECK(std::filesystem::file_size(dir.path() / "r.h5") == before);
  CHECK(ResultsFile::read(dir.path() / "r.h5").num_samples == 2);
  auto o = quiet(dir.path() / "r.h5", 2);
  o.overwrite = true;
  CHECK(run_campaign(b, o).complete);
  CHECK(ResultsFile::read(dir.path() / "r.h5").num_samples == 3);
}

TEST_CASE("a scenario is prepared once, shared, and prepared again with the same values after a release") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 2), "small.toml", dir.path()));
  const auto first = campaign.scenario(1, 0);
  CHECK(campaign.scenario(1, 0) == first);  // the same object while the campaign keeps it
  const RunKey key{1, 0, 1, 0};
  const auto before = campaign.run(key);
  campaign.release_scenario(1, 0);
  const auto again = campaign.scenario(1, 0);
  CHECK(again != first);                   // prepared anew ...
  CHECK(first->a_g_half_steps_mps2 == again->a_g_half_steps_mps2);  // ... with the same values
  for (int f = 0; f < 3; ++f) {
    CHECK(std::ranges::equal(first->reference.floor_displacement_m(f), again->reference.floor_displacement_m(f)));
  }
  const auto after = campaign.run(key);
  for (int j = 0; j < kNumCriteria; ++j) CHECK(std::bit_cast<std::uint64_t>(after.criteria[j]) == std::bit_cast<std::uint64_t>(before.criteria[j]));
  CHECK_THROWS_AS(campaign.scenario(9, 0), std::out_of_range);
}

TEST_CASE("controllers meet the same plants and the same noise, and a run replays exactly") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 4), "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "r.h5", 2));
  const auto r = ResultsFile::read(dir.path() / "r.h5");
  // Sample 0 is nominal, the others are drawn.
  CHECK(r.sample_values[0] == 3.3);
  CHECK(r.sample_values[4] != 3.3);
  for (std::uint64_t i = 0; i < campaign.num_samples(); ++i) {
    RunKey pi{i, 0, 1, 0}, smc{i, 1, 1, 0};
    CHECK(campaign.noise_key(pi).stream == campaign.noise_key(smc).stream);
    CHECK(campaign.run_plant(pi).a3_per_s == campaign.run_plant(smc).a3_per_s);
    CHECK(campaign.noise_key(pi).stream != campaign.noise_key(RunKey{i, 0, 0, 0}).stream);
  }
  const RunKey key{3, 1, 1, 0};
  const auto replay = campaign.run(key);
  const auto& comb = r.combinations[r.combination_index(1, 1, 0)];
  for (int j = 0; j < 9; ++j) CHECK(replay.criteria[j] == comb.criteria[3 * 9 + static_cast<std::size_t>(j)]);
}

TEST_CASE("the results schema round-trips and is laid out as documented") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 2, 6.0, "[histories]\nkeep = \"worst\"\ncount = 2\ncriterion = \"J4\"\n"),
                                           "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "r.h5", 2));
  const auto r = ResultsFile::read(dir.path() / "r.h5");
  CHECK(r.study_name == "small");
  CHECK(r.study_hash == campaign.study().hash());
  CHECK(r.study_text == campaign.study().text);
  CHECK(r.controllers == std::vector<std::string>{"PI-P", "SMC"});
  CHECK(r.cases == std::vector<std::string>{"1", "3"});
  CHECK(r.motions == std::vector<std::string>{"quake"});
  CHECK(r.parameter_names == std::vector<std::string>{"a3", "beta1", "beta2", "ke"});
  CHECK(r.runs_done() == 12);
  CHECK_FALSE(r.finished_at.empty());
  // Raw layout, as h5py or MATLAB would read it.
  const h5::Handle f = h5::open_file_read(dir.path() / "r.h5");
  std::size_t rows = 0, cols = 0;
  const auto j = h5::read_matrix(f.id(), "runs/SMC/case3/quake/J", rows, cols);
  CHECK(rows == 3);
  CHECK(cols == 9);
  CHECK(h5::read_vector(f.id(), "samples/ke").size() == 3);
  CHECK(h5::read_string_attribute(f.id(), "format") == "rths-results");
  // Worst-2 by J4 histories kept for each of the 4 combinations, by replay.
  const auto comb = r.combinations[r.combination_index(1, 1, 0)];
  std::size_t worst = 0;
  for (std::size_t i = 1; i < 3; ++i) worst = comb.criteria[i * 9 + 3] > comb.criteria[worst * 9 + 3] ? i : worst;
  const auto path = "histories/SMC/case3/quake/sample_" + std::to_string(worst);
  REQUIRE(h5::exists(f.id(), path));
  CHECK(h5::read_vector(f.id(), path + "/x_m").size() == static_cast<std::size_t>(campaign.scenario(1, 0)->num_ticks()));
  CHECK(h5::read_string_attribute(h5::open_group(f.id(), path).id(), "reason") == "worst J4 #1");
}

TEST_CASE("export writes one exactly round-tripping row per run, sorted") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 2), "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "r.h5", 2));
  const auto r = ResultsFile::read(dir.path() / "r.h5");
  const std::string csv = export_csv(r);
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < csv.size()) {
    const auto nl = csv.find('\n', pos);
    lines.push_back(csv.substr(pos, nl - pos));
    pos = nl + 1;
  }
  REQUIRE(lines.size() == 1 + 12);
  CHECK(lines[0] == "sample,controller,case,motion,a3,beta1,beta2,ke,J1,J2,J3,J4,J5,J6,J7,J8,J9,status,force_margin,"
                    "peak_command,command_margin,stability_margin,delay_margin_ms,margin_basis,delay_tolerance_ms,"
                    "delay_tolerance_capped");
  CHECK(lines[1].rfind("0,PI-P,1,quake,3.3,425,99976,1190000,", 0) == 0);
  CHECK(lines[2].rfind("0,PI-P,3,quake,", 0) == 0);
  CHECK(lines[3].rfind("0,SMC,1,quake,", 0) == 0);
  CHECK(lines[5].rfind("1,PI-P,1,quake,", 0) == 0);
  // Every number parses back to the stored double.
  std::vector<std::string> cells;
  std::string cell;
  for (char c : lines[6] + ",") {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  REQUIRE(cells.size() == 26);  // ..., J9, status, force_margin, peak_command, command_margin, stability, delay,
                                // margin_basis, delay_tolerance_ms, delay_tolerance_capped
  CHECK(std::stod(cells[4]) == r.sample_values[1 * 4 + 0]);
  const auto& comb = r.combinations[r.combination_index(0, 1, 0)];  // row 6: sample 1, PI-P, case 3
  for (int j = 0; j < 9; ++j) CHECK(std::stod(cells[8 + static_cast<std::size_t>(j)]) == comb.criteria[9 + static_cast<std::size_t>(j)]);
  CHECK(cells[17] == "ok");
  CHECK(std::stod(cells[18]) == comb.force_margin[1]);
  CHECK(std::stod(cells[20]) == comb.command_margin[1]);
  CHECK(std::stod(cells[21]) == comb.stability_margin_per_s[1]);
  CHECK(std::stod(cells[22]) == comb.delay_margin_ms[1]);
  CHECK(cells[23] == "exact");  // PI-P: a linear law
  CHECK(cells[24] == "nan");    // no [stability] delay_tolerance in this study
  CHECK(cells[25] == "0");
  CHECK(comb.force_margin[1] > 0.0);
  CHECK(comb.stability_margin_per_s[1] > 0.0);
}

TEST_CASE("summary tables and the paired comparison") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 5), "small.toml", dir.path()));
  run_campaign(campaign, quiet(dir.path() / "r.h5", 2));
  const auto r = ResultsFile::read(dir.path() / "r.h5");
  const auto text = render(summary_tables(r, TableFormat::kText), TableFormat::kText);
  CHECK_THAT(text, Catch::Contains("PI-P") && Catch::Contains("J9") && Catch::Contains("CI95"));
  const auto latex = render(summary_tables(r, TableFormat::kLatex), TableFormat::kLatex);
  CHECK_THAT(latex, Catch::Contains("\\toprule") && Catch::Contains("\\midrule") && Catch::Contains("$J_{1}$ (ms)"));
  CHECK_THAT(latex, Catch::Contains("J1-J9 on the nominal plant"));
  const auto tables = comparison_tables(r, "SMC", "PI-P");
  REQUIRE(tables.size() == 1);
  REQUIRE(tables[0].rows.size() == 2 * 9);
  // SMC tracks better than PI-P on every sample for J2.
  CHECK(tables[0].rows[1][2].text == "J2");
  CHECK(tables[0].rows[1][4].value == 1.0);
  CHECK_THROWS_WITH(comparison_tables(r, "SMC", "LQG"), Catch::Contains("unknown controller 'LQG'"));
}
