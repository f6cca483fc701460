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
