#include <catch2/catch.hpp>
#include <cstring>

#include "campaign_fixture.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/shard_merge.hpp"

using namespace rths;

namespace {

CampaignRunOptions shard_options(const std::filesystem::path& out, std::uint32_t k, std::uint32_t n) {
  CampaignRunOptions o;
  o.output = out;
  o.shard_index = k;
  o.shard_count = n;
  o.threads = 1;
  o.progress = CampaignRunOptions::Progress::kNone;
  return o;
}

}  // namespace

TEST_CASE("shards plus merge equal the single run, bit for bit") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 6), "small.toml", dir.path()));
  run_campaign(campaign, shard_options(dir.path() / "single.h5", 0, 1));
  std::vector<std::filesystem::path> shards;
  std::uint64_t runs = 0;
  for (std::uint32_t k = 0; k < 3; ++k) {
    shards.push_back(dir.path() / ("s" + std::to_string(k) + ".h5"));
    const auto s = run_campaign(campaign, shard_options(shards.back(), k, 3));
    CHECK(s.complete);
    runs += s.runs_total;
    const auto f = ResultsFile::read(shards.back());
    CHECK(f.shard_index == k);
    CHECK(f.shard_count == 3);
    CHECK(f.runs_done() == s.runs_total);
  }
  CHECK(runs == campaign.num_runs());
  std::reverse(shards.begin(), shards.end());  // order does not matter
  const ResultsFile merged = merge_shards(shards);
  const ResultsFile single = ResultsFile::read(dir.path() / "single.h5");
  CHECK(merged.complete);
  CHECK(merged.shard_count == 1);
  REQUIRE(merged.combinations.size() == single.combinations.size());
  for (std::size_t c = 0; c < merged.combinations.size(); ++c) {
    CHECK(merged.combinations[c].status == single.combinations[c].status);
    CHECK(std::memcmp(merged.combinations[c].criteria.data(), single.combinations[c].criteria.data(),
                      single.combinations[c].criteria.size() * sizeof(double)) == 0);
  }
  merged.write(dir.path() / "merged.h5");
  CHECK(ResultsFile::read(dir.path() / "merged.h5").runs_done() == campaign.num_runs());
}

TEST_CASE("merge refuses foreign, duplicate, missing and incomplete shards, naming them") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 3), "small.toml", dir.path()));
  const Campaign other(Study::from_text(test::small_study(dir, 4), "small.toml", dir.path()));
  const auto s0 = dir.path() / "s0.h5", s1 = dir.path() / "s1.h5", s2 = dir.path() / "s2.h5";
  run_campaign(campaign, shard_options(s0, 0, 3));
  run_campaign(campaign, shard_options(s1, 1, 3));
  run_campaign(campaign, shard_options(s2, 2, 3));
  CHECK_NOTHROW(merge_shards({s0, s1, s2}));

  const auto foreign = dir.path() / "foreign.h5";
  run_campaign(other, shard_options(foreign, 2, 3));
  CHECK_THROWS_WITH(merge_shards({s0, s1, foreign}), Catch::Contains("foreign.h5") && Catch::Contains("hash"));
  CHECK_THROWS_WITH(merge_shards({s0, s1, s1}), Catch::Contains("shard 1 of 3 given twice"));
  CHECK_THROWS_WITH(merge_shards({s0, s2}), Catch::Contains("missing shard 1"));
  CHECK_THROWS_WITH(merge_shards({s1}), Catch::Contains("missing shards 0, 2"));

  const auto half = dir.path() / "half.h5";
  auto o = shard_options(half, 1, 3);
  o.batch_runs = 1;
  o.stop_after_runs = 2;
  run_campaign(campaign, o);  // killed early: its journal holds 2 runs, no shard file yet
  CHECK_FALSE(std::filesystem::exists(half));
  // A shard file written with runs pending (as a snapshot would be) is refused as incomplete.
  ResultsFile partial = ResultsFile::read(s1);
  partial.combinations[0].status[1] = kPendingStatus;
  partial.complete = false;
  partial.write(half);
  CHECK_THROWS_WITH(merge_shards({s0, half, s2}), Catch::Contains("half.h5") && Catch::Contains("incomplete"));
  // Resuming the killed shard finishes it; then the merge goes through.
  o.stop_after_runs = 0;
  o.overwrite = false;
  std::filesystem::remove(half);
  CHECK(run_campaign(campaign, o).complete);
  CHECK_NOTHROW(merge_shards({s0, half, s2}));
}

TEST_CASE("a shard file is not resumed as another shard") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 2), "small.toml", dir.path()));
  run_campaign(campaign, shard_options(dir.path() / "x.h5", 0, 2));
  CHECK_THROWS_WITH(run_campaign(campaign, shard_options(dir.path() / "x.h5", 1, 2)),
                    Catch::Contains("holds shard 0 of 2"));
  CHECK(shard_path("results/a.h5", 2, 4) == std::filesystem::path("results/a.shard-2-of-4.h5"));
}

TEST_CASE("the shards' run counts are those of index mod N, and add up to the study") {
  for (std::uint64_t samples : {1u, 7u, 64u}) {
    const RunIndex runs(samples, 2, 3, 4);
    for (std::uint32_t count : {1u, 2u, 5u, 1000u}) {
      std::uint64_t total = 0;
      for (std::uint32_t k = 0; k < count; ++k) {
        std::uint64_t brute = 0;
        for (std::uint64_t i = 0; i < runs.num_runs(); ++i) brute += RunIndex::in_shard(i, k, count);
        CHECK(runs.runs_in_shard(k, count) == brute);
        total += brute;
      }
      CHECK(total == runs.num_runs());
    }
  }
}
