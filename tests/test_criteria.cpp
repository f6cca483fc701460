#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "rths/simulation/criteria.hpp"
#include "rths/types.hpp"

using namespace rths;

namespace {

/// A broadband test signal: a sum of incommensurate sines (sharp correlation peak).
std::vector<double> signal(std::size_t n) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt_s;
    s[i] = 0.01 * std::sin(2 * M_PI * 1.3 * t) + 0.004 * std::sin(2 * M_PI * 7.1 * t + 0.4) +
           0.002 * std::sin(2 * M_PI * 23.7 * t + 1.1) + 0.001 * std::sin(2 * M_PI * 61.0 * t);
  }
  return s;
}

double sample_std(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

TEST_CASE("J1 finds a known delay and rounds it to 0.1 ms") {
  const std::size_t n = 40000;
  const auto target = signal(n + 64);
  for (int delay : {0, 1, 19, 33, 49}) {
    std::vector<double> t(target.begin() + 64, target.end());
    std::vector<double> m(target.begin() + 64 - delay, target.end() - delay);  // m[i] = t[i − delay]
    CHECK(best_correlation_lag(t, m) == delay);
    CriteriaSignals s{t, m, t, t, t, t, t};
    CHECK(compute_criteria(s, kDt_s)[0] == std::round(10000.0 * delay / 4096.0) / 10.0);
  }
  CHECK(std::round(10000.0 * 19 / 4096.0) / 10.0 == 4.6);
}

TEST_CASE("J2–J9 on signals with known NRMS and peak errors") {
  const auto xt = signal(30000);
  const double mean_t = [&] { double m = 0; for (double x : xt) m += x; return m / xt.size(); }();
  std::vector<double> xmeas(xt.size()), xr1(xt.size()), x2(xt.size()), xr2(xt.size()), x3(xt.size()), xr3(xt.size());
  for (std::size_t i = 0; i < xt.size(); ++i) {
    xmeas[i] = xt[i] + 0.1 * (xt[i] - mean_t) + 0.002;  // NRMS 10 % (the offset has no std)
    xr1[i] = 0.8 * xt[i];
    x2[i] = 2.0 * xt[i];
    xr2[i] = 2.5 * xt[i];
    x3[i] = -xt[i];
    xr3[i] = -1.25 * xt[i];
  }
  const Criteria c = compute_criteria({xt, xmeas, x2, x3, xr1, xr2, xr3}, kDt_s);
  double peak_t = 0, peak_d = 0, peak_r1 = 0, peak_d1 = 0;
  std::vector<double> d1(xt.size());
  for (std::size_t i = 0; i < xt.size(); ++i) {
    peak_t = std::max(peak_t, std::abs(xt[i]));
    peak_d = std::max(peak_d, std::abs(xmeas[i] - xt[i]));
    peak_r1 = std::max(peak_r1, std::abs(xr1[i]));
    peak_d1 = std::max(peak_d1, std::abs(xmeas[i] - xr1[i]));
    d1[i] = xmeas[i] - xr1[i];
  }
  CHECK(c[1] == Approx(10.0).epsilon(1e-12));
  CHECK(c[2] == Approx(100.0 * peak_d / peak_t).epsilon(1e-12));
  CHECK(c[3] == Approx(100.0 * sample_std(d1) / sample_std(xr1)).epsilon(1e-12));
  CHECK(c[4] == Approx(100.0 * peak_d1 / peak_r1).epsilon(1e-12));
  CHECK(c[5] == Approx(20.0).epsilon(1e-12));  // |2 − 2.5| / 2.5
  CHECK(c[6] == Approx(20.0).epsilon(1e-12));  // |−1 + 1.25| / 1.25
  CHECK(c[7] == Approx(20.0).epsilon(1e-12));
  CHECK(c[8] == Approx(20.0).epsilon(1e-12));
}

TEST_CASE("the block-by-block sums keep two-pass accuracy at any length and under a large offset") {
  // Numerics version 4 forms J2–J9's sums of squares per 256-tick block and merges the blocks
  // pairwise, and centres J1 on the first block's means: compared here with a two-pass reference in
  // long double, on lengths around the block boundaries and on signals offset by 500 times their
  // amplitude (where one-pass sums of squares would lose most of their digits).
  for (const std::size_t n : {std::size_t{51}, std::size_t{255}, std::size_t{256}, std::size_t{257}, std::size_t{305},
                              std::size_t{306}, std::size_t{511}, std::size_t{513}, std::size_t{30001}}) {
    for (const double offset : {0.0, 5.0}) {
      INFO("n = " << n << ", offset " << offset);
      const auto base = signal(n + 64);
      std::vector<double> a(n), b(n);
      for (std::size_t i = 0; i < n; ++i) {
        b[i] = offset + base[i + 64];
        a[i] = offset + 1.1 * base[i + 64] + 0.3 * base[i + 60];  // a delayed share, so that a − b is not b's shape
      }
      long double mean_d = 0, mean_b = 0;
      for (std::size_t i = 0; i < n; ++i) {
        mean_d += static_cast<long double>(a[i]) - b[i];
        mean_b += b[i];
      }
      mean_d /= n;
      mean_b /= n;
      long double ss_d = 0, ss_b = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const long double d = static_cast<long double>(a[i]) - b[i] - mean_d, c = b[i] - mean_b;
        ss_d += d * d;
        ss_b += c * c;
      }
      const double reference = static_cast<double>(100.0L * std::sqrt(ss_d / ss_b));
      CHECK(nrms_error_percent(a, b) == Approx(reference).epsilon(1e-12));
    }
  }
  // J1 on the offset signals finds the delay as on the centred ones.
  const std::size_t n = 20000;
  const auto target = signal(n + 64);
  for (int delay : {0, 7, 49}) {
    std::vector<double> t(n), m(n);
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = 5.0 + target[i + 64];
      m[i] = 5.0 + target[i + 64 - static_cast<std::size_t>(delay)];
    }
    CHECK(best_correlation_lag(t, m) == delay);
  }
}

TEST_CASE("criteria reject mismatched or too-short signals") {
  std::vector<double> a(100, 1.0), b(99, 1.0);
  CHECK_THROWS(nrms_error_percent(a, b));
  std::vector<double> tiny(10, 1.0);
  CHECK_THROWS(best_correlation_lag(tiny, tiny));
}

TEST_CASE("criteria are declared once: names, units, groups, and a parser for any number of digits") {
  const auto& schema = criteria_schema();
  REQUIRE(schema.size() == static_cast<std::size_t>(kNumCriteria));
  for (int i = 0; i < kNumCriteria; ++i) {
    const auto& c = schema[static_cast<std::size_t>(i)];
    INFO(c.name);
    CHECK(c.name == "J" + std::to_string(i + 1));
    CHECK(c.unit == (i == 0 ? "ms" : "%"));
    CHECK(c.paper_group == (i < 5 ? 0 : 1));
    CHECK_FALSE(c.measures.empty());
    CHECK(parse_criterion(c.name) == i);
    CHECK(parse_criterion("j" + std::string(c.name.substr(1))) == i);
  }
  CHECK(criterion_label(0) == "J1 (ms)");
  CHECK(criterion_label(3) == "J4 (%)");
  CHECK(criterion_latex(3) == "$J_{4}$ (\\%)");
  CHECK_FALSE(parse_criterion("J0").has_value());
  CHECK_FALSE(parse_criterion("J10").has_value());  // multi-digit names parse; J10 is not declared (yet)
  CHECK_FALSE(parse_criterion("J04").has_value());
  CHECK_FALSE(parse_criterion("J").has_value());
  CHECK_FALSE(parse_criterion("K4").has_value());
  CHECK_FALSE(parse_criterion("J4x").has_value());
  CHECK(criterion_range_text() == "J1 ... J9");
}
