#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "rths/stats/statistics.hpp"

using namespace rths;

TEST_CASE("descriptive statistics on a small fixture, computed by hand") {
  // values 1..10 and a NaN that must be skipped.
  std::vector<double> v = {7, 2, 9, 4, std::numeric_limits<double>::quiet_NaN(), 1, 10, 3, 8, 5, 6};
  const auto s = describe(v);
  CHECK(s.count == 10);
  CHECK(s.mean == Approx(5.5));
  CHECK(s.std == Approx(std::sqrt(82.5 / 9.0)));  // Σ(x − 5.5)² = 82.5
  CHECK(s.min == 1.0);
  CHECK(s.max == 10.0);
  CHECK(s.p50 == Approx(5.5));
  CHECK(s.p5 == Approx(1.45));   // position 0.05·9 = 0.45 → 1 + 0.45
  CHECK(s.p95 == Approx(9.55));  // position 8.55 → 9 + 0.55
  // t(0.975, 9) = 2.262157
  CHECK(s.ci95_low == Approx(5.5 - 2.262157 * s.std / std::sqrt(10.0)).epsilon(1e-6));
  CHECK(s.ci95_high == Approx(5.5 + 2.262157 * s.std / std::sqrt(10.0)).epsilon(1e-6));
}

TEST_CASE("paired comparison: share better, mean difference and its interval") {
  const std::vector<double> a = {1, 2, 3, 4, 5};
  const std::vector<double> b = {2, 2, 5, 3, 7};
  const auto c = compare_paired(a, b);  // differences −1, 0, −2, 1, −2
  CHECK(c.count == 5);
  CHECK(c.share_a_better == Approx(3.5 / 5.0));  // three wins, one tie
  CHECK(c.mean_difference == Approx(-0.8));
  const double sd = std::sqrt((0.04 + 0.64 + 1.44 + 3.24 + 1.44) / 4.0);
  CHECK(c.ci95_high == Approx(-0.8 + 2.776445 * sd / std::sqrt(5.0)).epsilon(1e-6));
  CHECK(t_quantile_975(1e6) == Approx(1.959964).epsilon(1e-5));
}

TEST_CASE("statistics of an empty or single sample") {
  const auto empty = describe(std::vector<double>{});
  CHECK(empty.count == 0);
  CHECK(std::isnan(empty.mean));
  const auto one = describe(std::vector<double>{3.0});
  CHECK(one.mean == 3.0);
  CHECK(std::isnan(one.std));
}

TEST_CASE("statistics are declared once: names parse back, objectives and tables read the declaration") {
  for (const StatisticInfo& info : statistic_schema()) {
    const Statistic s{info.kind, info.has_level ? (info.kind == StatisticKind::kCvar ? 90.0 : 2.5) : 0.0};
    INFO(s.name());
    const auto parsed = parse_statistic(s.name());
    REQUIRE(parsed.has_value());
    CHECK(*parsed == s);
    CHECK_FALSE(s.description().empty());
  }
  CHECK(Statistic{StatisticKind::kPercentile, 95.0}.name() == "p95");
  CHECK(Statistic{StatisticKind::kCvar, 95.0}.name() == "cvar95");
  CHECK(Statistic{StatisticKind::kCi95Low, 0.0}.header() == "CI95 low");
  std::string why;
  CHECK_FALSE(parse_statistic("median", &why));
  CHECK(why == "mean, std, min, pNN, max or cvarNN");
  CHECK_FALSE(parse_statistic("p101", &why));
  CHECK(why == "a percentile in [0, 100]");
  CHECK_FALSE(parse_statistic("cvar100", &why));
  CHECK(why == "a cvar level in (0, 100)");
  CHECK_FALSE(parse_statistic("p9x", &why));
  CHECK(why == "a number after 'p', e.g. p95");
  // The tuning file's names, in the journal's record order.
  std::vector<std::string> recorded;
  for (const Statistic& s : recorded_statistics()) recorded.push_back(s.name());
  CHECK(recorded == std::vector<std::string>{"mean", "p50", "p95", "max", "cvar95"});
  // rths summary's columns are the declared ones, the interval's two ends last.
  const auto columns = summary_statistics();
  REQUIRE(columns.size() >= 2);
  CHECK(columns[columns.size() - 2].kind == StatisticKind::kCi95Low);
  CHECK(columns.back().kind == StatisticKind::kCi95High);
}

TEST_CASE("one formula per statistic: describe, the objective's statistic and the recorded statistics agree") {
  const std::vector<double> v = {7, 2, 9, 4, std::numeric_limits<double>::quiet_NaN(), 1, 10, 3, 8, 5, 6};
  const auto d = describe(v);
  const SampleValues values(v);
  CHECK(values.count() == 10);
  CHECK(values.statistic({StatisticKind::kMean}) == d.mean);
  CHECK(values.statistic({StatisticKind::kStd}) == d.std);
  CHECK(values.statistic({StatisticKind::kPercentile, 95.0}) == d.p95);
  CHECK(values.statistic({StatisticKind::kCi95High}) == d.ci95_high);
  CHECK(values.statistic({StatisticKind::kCvar, 80.0}) == Approx(9.5));  // the worst ceil(0.2·10) = 2
  CHECK(std::isnan(SampleValues(std::vector<double>{}).statistic({StatisticKind::kMax})));
  CHECK(SampleValues(std::vector<double>{}).statistic({StatisticKind::kCount}) == 0.0);
  // The tuner's recorded statistics: over the runs that finished ok, not those that reached the
  // force limit (which have criteria) nor those that stopped.
  std::vector<RunRecord> runs(4);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].criteria[3] = static_cast<double>(i + 1);
    runs[i].criteria[0] = std::numeric_limits<double>::quiet_NaN();
  }
  runs[2].status = RunStatus::kForceLimit;
  runs[3].status = RunStatus::kDiverged;
  const CriteriaStatistics s = criteria_statistics(runs);
  CHECK(s.values[0][3] == Approx(1.5));  // mean of 1 and 2 (3 reached the force limit)
  CHECK(s.values[3][3] == 2.0);          // max
  CHECK(std::isnan(s.values[0][0]));     // J1 NaN in every run: skipped, none left
}

TEST_CASE("a paired comparison without pairs has no estimates and no p-value") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> a = {1.0, nan}, b = {nan, 2.0};
  const auto c = compare_paired(a, b);
  CHECK(c.count == 0);
  CHECK(std::isnan(c.mean_difference));
  CHECK(std::isnan(c.median_difference.median));
  CHECK(std::isnan(c.median_difference.low));
  CHECK(std::isnan(c.wilcoxon.p_value));
}
