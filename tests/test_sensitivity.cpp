#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "campaign_fixture.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/study/sampler.hpp"
#include "rths/stats/sensitivity.hpp"

using namespace rths;

TEST_CASE("ranks give ties their average rank") {
  const std::vector<double> v = {10, 30, 20, 20, 5};
  CHECK(ranks(v) == std::vector<double>{2, 5, 3.5, 3.5, 1});
}

TEST_CASE("Spearman and PRCC find the one parameter a model depends on") {
  const std::size_t n = 600;
  const UnitCubeSampler s(SamplingMethod::kMonteCarlo, 8, n, {1, 2, 3, 4});
  std::vector<std::vector<double>> x(4, std::vector<double>(n));
  std::vector<double> y(n), y_linear(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto u = s.point(i);
    for (std::size_t d = 0; d < 4; ++d) x[d][i] = u[d];
    y[i] = std::exp(3.0 * x[2][i]);                          // monotone in x3 only
    y_linear[i] = 2.0 * x[0][i] + x[1][i] + 0.01 * u[3];    // x1, x2 strongly; x4 barely
  }
  for (std::size_t d = 0; d < 4; ++d) {
    const auto c = spearman(x[d], y);
    INFO("dimension " << d << " rho " << c.rho << " p " << c.p_value);
    if (d == 2) {
      CHECK(c.rho == Approx(1.0));
      CHECK(c.p_value < 1e-12);
    } else {
      CHECK(std::abs(c.rho) < 0.15);  // standard error 1/√n ≈ 0.04
    }
  }
  const auto partial = prcc(x, y);
  CHECK(partial[2].rho > 0.99);
  for (std::size_t d : {0u, 1u, 3u}) CHECK(std::abs(partial[d].rho) < 0.15);
  const auto lin = prcc(x, y_linear);
  CHECK(lin[0].rho > 0.9);
  CHECK(lin[1].rho > 0.9);
  CHECK(std::abs(lin[2].rho) < 0.15);
  CHECK(lin[2].p_value > 1e-3);
}

TEST_CASE("Sobol indices of the Ishigami function match the analytic values") {
  // f = sin x1 + 7 sin² x2 + 0.1 x3⁴ sin x1, x ~ U(−π, π)³ (Ishigami and Homma 1990).
  const double a = 7.0, b = 0.1, pi = std::numbers::pi;
  const double v1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2);
  const double v2 = a * a / 8;
  const double v13 = b * b * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50);
  const double var = v1 + v2 + v13;
  const double s_first[] = {v1 / var, v2 / var, 0.0};
  const double s_total[] = {(v1 + v13) / var, v2 / var, v13 / var};
  const std::uint64_t n = 8192;
  const SaltelliDesign design(21, n, 3);
  REQUIRE(design.size() == n * 5);
  auto f = [&](const std::vector<double>& u) {
    const double x1 = -pi + 2 * pi * u[0], x2 = -pi + 2 * pi * u[1], x3 = -pi + 2 * pi * u[2];
    return std::sin(x1) + a * std::pow(std::sin(x2), 2) + b * std::pow(x3, 4) * std::sin(x1);
  };
  std::vector<double> fa(n), fb(n);
  std::vector<std::vector<double>> fab(3, std::vector<double>(n));
  for (std::uint64_t r = 0; r < n; ++r) {
    fa[r] = f(design.point(r));
    fb[r] = f(design.point(n + r));
    for (std::uint64_t i = 0; i < 3; ++i) fab[i][r] = f(design.point((2 + i) * n + r));
  }
  const auto idx = sobol_indices(fa, fb, fab, 200, 3);
  for (int i = 0; i < 3; ++i) {
    INFO("x" << i + 1 << ": S1 " << idx[i].first << " [" << idx[i].first_low << ", " << idx[i].first_high << "] vs "
              << s_first[i] << "; ST " << idx[i].total << " vs " << s_total[i]);
    CHECK(idx[i].first == Approx(s_first[i]).margin(0.03));
    CHECK(idx[i].total == Approx(s_total[i]).margin(0.03));
    CHECK(idx[i].first_low <= idx[i].first);
    CHECK(idx[i].first <= idx[i].first_high);
    CHECK(idx[i].total_high - idx[i].total_low < 0.15);
  }
  // An offset far above the spread (as J's mean is above its spread) changes nothing: the
  // first-order estimator works on centred outputs. Uncentred, S1's interval would widen
  // with the offset's square.
  for (const double offset : {1e3, -5e4}) {
    auto shift = [&](std::vector<double> v) {
      for (auto& x : v) x += offset;
      return v;
    };
    std::vector<std::vector<double>> fab_shifted;
    for (const auto& v : fab) fab_shifted.push_back(shift(v));
    const auto moved = sobol_indices(shift(fa), shift(fb), fab_shifted, 200, 3);
    for (int i = 0; i < 3; ++i) {
      INFO("offset " << offset << ", x" << i + 1);
      CHECK(moved[i].first == Approx(idx[i].first).margin(1e-6));
      CHECK(moved[i].first_low == Approx(idx[i].first_low).margin(1e-6));
      CHECK(moved[i].first_high == Approx(idx[i].first_high).margin(1e-6));
      CHECK(moved[i].total == Approx(idx[i].total).margin(1e-6));
      CHECK(moved[i].total_high == Approx(idx[i].total_high).margin(1e-6));
    }
  }
}

TEST_CASE("a Saltelli study whose J depends on one parameter: the tables say so") {
  // A test-only model: the runs are not simulated; J is set from a3 alone on the study's samples.
  test::TempDir dir;
  const std::string text = test::small_study(dir, 256).replace(test::small_study(dir, 256).find("seed = 99"), 9,
                                                               "seed = 99\nmethod = \"saltelli\"");
  const Campaign campaign(Study::from_text(text, "saltelli.toml", dir.path()));
  REQUIRE(campaign.num_samples() == 1 + 256 * 6);  // nominal + N (d + 2), d = 4
  ResultsFile r = results_skeleton(campaign);
  REQUIRE(r.saltelli_base == 256);
  REQUIRE(r.design_parameters == std::vector<std::string>{"a3", "beta1", "beta2", "ke"});
  for (auto& comb : r.combinations) {
    for (std::uint64_t i = 0; i < r.num_samples; ++i) {
      comb.status[i] = 0;
      for (int j = 0; j < 9; ++j) comb.criteria[i * 9 + static_cast<std::size_t>(j)] = 10.0 + std::pow(r.sample_values[i * 4], 2);
    }
  }
  const auto tables = sensitivity_tables(r, 100);
  REQUIRE(tables.size() == 2);
  // Rows for PI-P, case 1, J2: parameters in order a3, beta1, beta2, ke.
  const auto& corr = tables[0].rows;
  REQUIRE(corr.size() == 2 * 2 * 1 * 9 * 4);
  CHECK(corr[4][3].text == "J2");
  CHECK(corr[4][4].text == "a3");
  CHECK(corr[4][5].value > 0.95);  // monotone over the sampled a3 (mostly > 0)
  CHECK(corr[4][7].value > 0.95);
  CHECK(std::abs(corr[5][7].value) < 0.15);
  const auto& sob = tables[1].rows;
  CHECK(sob[4][4].text == "a3");
  CHECK(sob[4][5].value == Approx(1.0).margin(0.1));  // S1(a3)
  CHECK(sob[4][8].value == Approx(1.0).margin(0.1));  // ST(a3)
  for (int p = 5; p < 8; ++p) {
    CHECK(std::abs(sob[static_cast<std::size_t>(p)][5].value) < 0.05);
    CHECK(std::abs(sob[static_cast<std::size_t>(p)][8].value) < 0.05);
  }
}
