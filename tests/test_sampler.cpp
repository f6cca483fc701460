#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>

#include "rths/study/distribution.hpp"
#include "rths/study/sampler.hpp"

using namespace rths;

namespace {

void mean_std(const std::vector<double>& v, double& mean, double& std) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  std = std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

TEST_CASE("10,000 draws of each method match the benchmark's normals") {
  const std::vector<Distribution> dists = {Distribution::normal(3.3, 1.3), Distribution::normal(425.0, 3.3),
                                           Distribution::normal(9.9976e4, 3.3e3), Distribution::normal(1.19e6, 5e4)};
  for (auto method : {SamplingMethod::kMonteCarlo, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    const UnitCubeSampler s(method, 77, 10000, {1, 2, 3, 4});
    std::vector<std::vector<double>> x(4);
    for (std::uint64_t i = 0; i < 10000; ++i) {
      const auto u = s.point(i);
      for (int d = 0; d < 4; ++d) x[static_cast<std::size_t>(d)].push_back(dists[static_cast<std::size_t>(d)].quantile(u[static_cast<std::size_t>(d)]));
    }
    for (std::size_t d = 0; d < 4; ++d) {
      double m = 0, sd = 0;
      mean_std(x[d], m, sd);
      INFO("method " << to_string(method) << " dimension " << d);
      // MC: standard errors σ/√n = 1 % σ for the mean and ~0.7 % for σ; allow 4 standard errors.
      CHECK(std::abs(m - dists[d].mean) < 0.04 * dists[d].std);
      CHECK(sd == Approx(dists[d].std).epsilon(0.03));
    }
  }
}

TEST_CASE("Monte Carlo point i depends only on (seed, i, dimension id)") {
  const UnitCubeSampler a(SamplingMethod::kMonteCarlo, 5, 100, {11, 22});
  const UnitCubeSampler b(SamplingMethod::kMonteCarlo, 5, 3000, {22, 33, 11});
  CHECK(a.point(42)[0] == b.point(42)[2]);
  CHECK(a.point(42)[1] == b.point(42)[0]);
  const UnitCubeSampler c(SamplingMethod::kMonteCarlo, 6, 100, {11, 22});
  CHECK(a.point(42)[0] != c.point(42)[0]);
}

TEST_CASE("Latin hypercube: each of the n strata of every dimension is hit exactly once") {
  for (std::uint64_t n : {1ull, 7ull, 64ull, 1000ull}) {
    const UnitCubeSampler s(SamplingMethod::kLatinHypercube, 3, n, {1, 2, 3, 4});
    std::vector<std::set<std::uint64_t>> strata(4);
    for (std::uint64_t i = 0; i < n; ++i) {
      const auto u = s.point(i);
      for (std::size_t d = 0; d < 4; ++d) {
        REQUIRE(u[d] > 0.0);
        REQUIRE(u[d] < 1.0);
        strata[d].insert(static_cast<std::uint64_t>(u[d] * static_cast<double>(n)));
      }
    }
    for (const auto& st : strata) CHECK(st.size() == n);
  }
}

TEST_CASE("Sobol: the first 2^k points put one point in each of 2^k strata of every dimension") {
  for (int k : {1, 4, 8, 10}) {
    const std::uint64_t n = 1ull << k;
    for (std::uint64_t seed : {0ull, 12345ull}) {  // the random digital shift keeps the property
      const UnitCubeSampler s(SamplingMethod::kSobol, seed, n, {1, 2, 3, 4});
      std::vector<std::set<std::uint64_t>> strata(4);
      for (std::uint64_t i = 0; i < n; ++i) {
        const auto u = s.point(i);
        for (std::size_t d = 0; d < 4; ++d) strata[d].insert(static_cast<std::uint64_t>(u[d] * static_cast<double>(n)));
      }
      for (const auto& st : strata) CHECK(st.size() == n);
    }
  }
}

TEST_CASE("distributions map the unit interval by their inverse CDFs") {
  Distribution u;
  u.kind = Distribution::Kind::kUniform;
  u.lower = 2.0;
  u.upper = 6.0;
  CHECK(u.quantile(0.25) == Approx(3.0));
  const auto n = Distribution::normal(10.0, 2.0);
  CHECK(n.quantile(0.5) == Approx(10.0));
  CHECK(n.quantile(0.975) == Approx(10.0 + 2.0 * 1.959963985).epsilon(1e-8));
  Distribution t;
  t.kind = Distribution::Kind::kTruncatedNormal;
  t.mean = 3.3;
  t.std = 1.3;
  t.lower = 0.0;
  t.upper = 1e9;
  for (double q : {1e-9, 0.001, 0.5, 0.999}) CHECK(t.quantile(q) >= 0.0);
  Distribution l;
  l.kind = Distribution::Kind::kLognormal;
  l.mu = std::log(5.0);
  l.sigma = 0.1;
  CHECK(l.quantile(0.5) == Approx(5.0));
  CHECK(Distribution::fixed(7.0).quantile(0.9) == 7.0);
}
