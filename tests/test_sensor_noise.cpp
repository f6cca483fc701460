#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "rths/plant/sensor_noise.hpp"

using namespace rths;

TEST_CASE("sensor noise has the benchmark's variances and is white") {
  const SensorNoise noise({7, 3}, {}, kDt_s);
  CHECK(noise.displacement_sigma_m() == Approx(1.6e-5));
  CHECK(noise.force_sigma_N() == Approx(std::sqrt(1.16e-3 * 4096.0)));
  const int n = 200000;
  double sx = 0, sxx = 0, sf = 0, sff = 0, sxf = 0, lag1 = 0, prev = 0;
  for (int k = 0; k < n; ++k) {
    const auto v = noise.at_tick(static_cast<std::uint64_t>(k));
    const double x = v.displacement_m / 1.6e-5;
    const double f = v.force_N / noise.force_sigma_N();
    sx += x; sxx += x * x; sf += f; sff += f * f; sxf += x * f; lag1 += x * prev;
    prev = x;
  }
  // Standard errors: mean ~ 1/√n = 0.0022, variance ~ √(2/n) = 0.0032.
  CHECK(std::abs(sx / n) < 0.01);
  CHECK(std::abs(sf / n) < 0.01);
  CHECK(sxx / n == Approx(1.0).epsilon(0.015));
  CHECK(sff / n == Approx(1.0).epsilon(0.015));
  CHECK(std::abs(sxf / n) < 0.01);
  CHECK(std::abs(lag1 / n) < 0.01);
}

TEST_CASE("noise is a pure function of (seed, stream, tick)") {
  const SensorNoise a({11, 5}, {}, kDt_s);
  const SensorNoise b({11, 5}, {}, kDt_s);
  const SensorNoise other_stream({11, 6}, {}, kDt_s);
  const SensorNoise other_seed({12, 5}, {}, kDt_s);
  for (std::uint64_t k : {0ull, 1ull, 99999ull}) {
    CHECK(a.at_tick(k).displacement_m == b.at_tick(k).displacement_m);
    CHECK(a.at_tick(k).force_N == b.at_tick(k).force_N);
    CHECK(a.at_tick(k).displacement_m != other_stream.at_tick(k).displacement_m);
    CHECK(a.at_tick(k).displacement_m != other_seed.at_tick(k).displacement_m);
  }
  SensorNoiseOptions off;
  off.enabled = false;
  const SensorNoise silent({11, 5}, off, kDt_s);
  CHECK(silent.at_tick(3).displacement_m == 0.0);
  CHECK(silent.at_tick(3).force_N == 0.0);
}

TEST_CASE("SensorNoise::at_ticks gives at_tick's bits, for any start and count") {
  // The 1-lane loop takes its noise from at_ticks (8 ticks per vector, in the dispatched
  // instruction set); at_tick is the scalar reference. A wrong Philox counter, lane order or
  // transform shows as a differing value.
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  std::size_t compared = 0;
  for (const NoiseKey key : {NoiseKey{1, 0}, NoiseKey{11, 5}, NoiseKey{~0ull, ~0ull}, NoiseKey{0x9e3779b97f4a7c15ull, 3}}) {
    const SensorNoise noise(key, {}, kDt_s);
    for (const std::uint64_t k0 : {0ull, 1ull, 63ull, 64ull, 168610ull, (1ull << 32) - 3, (1ull << 63) + 5, ~0ull - 70}) {
      for (std::size_t count = 1; count <= SensorNoise::kMaxTicksAtOnce; count += count < 10 ? 1 : 9) {
        double x[SensorNoise::kMaxTicksAtOnce], f[SensorNoise::kMaxTicksAtOnce];
        noise.at_ticks(k0, count, x, f);
        for (std::size_t j = 0; j < count; ++j) {
          const auto one = noise.at_tick(k0 + j);
          INFO("seed " << key.seed << ", stream " << key.stream << ", tick " << k0 + j);
          REQUIRE(bits(x[j]) == bits(one.displacement_m));
          REQUIRE(bits(f[j]) == bits(one.force_N));
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 9000);  // 4 keys × 8 starts × 304 ticks
  // Disabled noise is zero; more ticks than one call computes is refused.
  SensorNoiseOptions off;
  off.enabled = false;
  double x[SensorNoise::kMaxTicksAtOnce], f[SensorNoise::kMaxTicksAtOnce];
  SensorNoise({3, 4}, off, kDt_s).at_ticks(7, 20, x, f);
  CHECK(x[0] == 0.0);
  CHECK(f[19] == 0.0);
  CHECK_THROWS_AS(SensorNoise({3, 4}, {}, kDt_s).at_ticks(0, SensorNoise::kMaxTicksAtOnce + 1, x, f),
                  std::invalid_argument);
}

TEST_CASE("the noise's normal variates have the normal law's first four moments and its tails to 5 sigma") {
  // 4·10⁷ ticks of one realisation, both noises (8·10⁷ standard normals), through at_ticks as the
  // 1-lane loop takes them. Standard errors for n = 8·10⁷: mean 1.1e-4, variance 1.6e-4,
  // skewness 2.7e-4, kurtosis 1.1e-3; counts beyond 4σ (p = 6.334e-5) and 5σ (p = 5.733e-7) are
  // Poisson: 5067 ± 71 and 45.9 ± 6.8. Bounds at about 5 standard errors.
  const SensorNoise noise({2020, 7}, {}, kDt_s);
  const double sx = noise.displacement_sigma_m(), sf = noise.force_sigma_N();
  constexpr std::uint64_t kTicks = 40'000'000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0, largest = 0;
  std::uint64_t beyond4 = 0, beyond5 = 0;
  double x[SensorNoise::kMaxTicksAtOnce], f[SensorNoise::kMaxTicksAtOnce];
  for (std::uint64_t k0 = 0; k0 < kTicks; k0 += SensorNoise::kMaxTicksAtOnce) {
    noise.at_ticks(k0, SensorNoise::kMaxTicksAtOnce, x, f);
    for (std::size_t j = 0; j < SensorNoise::kMaxTicksAtOnce; ++j) {
      for (const double z : {x[j] / sx, f[j] / sf}) {
        const double z2 = z * z;
        m1 += z;
        m2 += z2;
        m3 += z2 * z;
        m4 += z2 * z2;
        beyond4 += std::abs(z) > 4.0;
        beyond5 += std::abs(z) > 5.0;
        largest = std::fmax(largest, std::abs(z));
      }
    }
  }
  const double n = 2.0 * kTicks;
  CHECK(std::abs(m1 / n) < 6e-4);
  CHECK(std::abs(m2 / n - 1.0) < 8e-4);
  CHECK(std::abs(m3 / n) < 1.4e-3);
  CHECK(std::abs(m4 / n - 3.0) < 6e-3);
  CHECK(beyond4 > 4710);
  CHECK(beyond4 < 5420);
  CHECK(beyond5 > 15);
  CHECK(beyond5 < 80);
  // The radius's resolution (2⁻³², smallest 2⁻³³) bounds |z| at √(66 ln 2) = 6.77.
  CHECK(largest < 6.77);
  CHECK(largest > 5.0);
}

TEST_CASE("the noise's uniforms are exact and symmetric, and the words are Random123's Philox 4x32") {
  double angle = 0, radius = 0;
  uniforms_of_words<double>(0, 0, angle, radius);
  CHECK(angle == -1.0 + 0x1p-32);
  CHECK(radius == 0x1p-33);
  uniforms_of_words<double>(0xffffffffULL, 0xffffffffULL, angle, radius);
  CHECK(angle == 1.0 - 0x1p-32);
  CHECK(radius == 1.0 - 0x1p-33);
  uniforms_of_words<double>(0x80000000ULL, 0x80000000ULL, angle, radius);
  CHECK(angle == 0x1p-32);
  CHECK(radius == 0.5 + 0x1p-33);
  // Tick 2p's words are the pair's first two, tick 2p + 1's its last two.
  const std::uint64_t seed = 0x0123456789abcdefULL, stream = 0xfedcba9876543210ULL, p = 0x1122334455ULL;
  const r123::Philox4x32::key_type key = {{0x89abcdefU, 0x01234567U}};
  const r123::Philox4x32::ctr_type counter = {{0x22334455U, 0x11U, 0x76543210U, 0xfedcba98U}};
  const auto w = r123::Philox4x32{}(counter, key);
  CHECK(tick_words(seed, stream, 2 * p).angle == w[0]);
  CHECK(tick_words(seed, stream, 2 * p).radius == w[1]);
  CHECK(tick_words(seed, stream, 2 * p + 1).angle == w[2]);
  CHECK(tick_words(seed, stream, 2 * p + 1).radius == w[3]);
}
