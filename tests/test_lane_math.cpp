// rths's own log, sincos(π·) and Box–Muller (lane_math.hpp): accurate against the C library and
// Random123, and the same bits for one lane and for eight.
#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "rths/numerics/lane_math.hpp"
#include "test_util.hpp"


namespace {

using rths::test::same_bits;

struct Draw {
  double angle, radius;
  std::uint64_t bits0, bits1;
};

Draw draw(std::uint64_t k) {
  const r123::Philox2x64::ctr_type c = {{k, 11}};
  const r123::Philox2x64::key_type key = {{5}};
  const auto b = r123::Philox2x64{}(c, key);
  return {r123::uneg11<double>(b[0]), r123::u01<double>(b[1]), b[0], b[1]};
}

}  // namespace

TEST_CASE("log_of and sincospi_of are accurate to a few units in the last place") {
  double log_rel = 0.0, sin_abs = 0.0, cos_abs = 0.0, bm_abs = 0.0;
  for (std::uint64_t k = 0; k < 200000; ++k) {
    const Draw d = draw(k);
    const double l = rths::log_of(d.radius), ref = std::log(d.radius);
    if (ref != 0.0) log_rel = std::fmax(log_rel, std::fabs(l - ref) / std::fabs(ref));
    double s = 0.0, c = 0.0;
    rths::sincospi_of(d.angle, s, c);
    sin_abs = std::fmax(sin_abs, std::fabs(s - std::sin(M_PI * d.angle)));
    cos_abs = std::fmax(cos_abs, std::fabs(c - std::cos(M_PI * d.angle)));
    double x = 0.0, y = 0.0;
    rths::box_muller(d.angle, d.radius, x, y);
    const auto n = r123::boxmuller(d.bits0, d.bits1);
    bm_abs = std::fmax(bm_abs, std::fmax(std::fabs(x - n.x), std::fabs(y - n.y)));
  }
  CHECK(log_rel <= 4.5e-16);
  CHECK(sin_abs <= 1e-15);
  CHECK(cos_abs <= 1e-15);
  CHECK(bm_abs <= 1e-14);  // the normals Random123 gives with the C library's functions
  // Exact points and the ends of the ranges.
  CHECK(rths::log_of(1.0) == 0.0);
  CHECK(rths::log_of(0.5) == Approx(-std::log(2.0)).epsilon(1e-16));
  CHECK(rths::log_of(std::ldexp(1.0, -64)) == Approx(-64.0 * std::log(2.0)).epsilon(1e-16));
  for (const double v : {-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0}) {
    double s = 0.0, c = 0.0;
    rths::sincospi_of(v, s, c);
    CHECK(s == Approx(std::sin(M_PI * v)).margin(1e-15));
    CHECK(c == Approx(std::cos(M_PI * v)).margin(1e-15));
  }
}

TEST_CASE("log_of, sincospi_of and box_muller give the same bits for one lane and for eight") {
  using L = rths::Lanes<8>;
  for (std::uint64_t k = 0; k < 20000; k += 8) {
    L angle(0.0), radius(0.0);
    for (std::size_t i = 0; i < 8; ++i) {
      const Draw d = draw(k + i);
      rths::set_lane(angle, i, d.angle);
      rths::set_lane(radius, i, d.radius);
    }
    L x(0.0), y(0.0);
    rths::box_muller(angle, radius, x, y);
    const L l = rths::log_of(radius);
    for (std::size_t i = 0; i < 8; ++i) {
      double xs = 0.0, ys = 0.0;
      rths::box_muller(rths::lane_of(angle, i), rths::lane_of(radius, i), xs, ys);
      REQUIRE(same_bits(rths::lane_of(x, i), xs));
      REQUIRE(same_bits(rths::lane_of(y, i), ys));
      REQUIRE(same_bits(rths::lane_of(l, i), rths::log_of(rths::lane_of(radius, i))));
    }
  }
}

TEST_CASE("round_half_away gives std::round's bits in one lane and in eight") {
  using L = rths::Lanes<8>;
  const double big = 4503599627370496.0;  // 2^52, where doubles become integers
  std::vector<double> values = {0.0,  -0.0,  0.5,  -0.5, 1.5,   -1.5,  2.5,  -2.5, 0.49999999999999994,
                                -0.49999999999999994, 0.3, -0.3, big - 0.5, -(big - 0.5), big - 1.5, big, -big,
                                big + 1.0, 2.0 * big + 2.0, 1e300, -1e300, 5e-324, -5e-324, INFINITY, -INFINITY, NAN};
  std::uint64_t state = 12345;
  for (int i = 0; i < 20000; ++i) {  // integers and halves around them at many scales, and in between
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double scale = std::ldexp(1.0, static_cast<int>(state >> 58) - 8);
    const double v = std::floor(static_cast<double>(state >> 11) * 0x1p-53 * 4096.0) * scale * 0.5;
    values.push_back((state & 1) ? v : -v);
    values.push_back(std::nextafter(values.back(), 0.0));
  }
  while (values.size() % 8 != 0) values.push_back(0.25);
  for (std::size_t k = 0; k < values.size(); k += 8) {
    L x(0.0);
    for (std::size_t i = 0; i < 8; ++i) rths::set_lane(x, i, values[k + i]);
    const L r = rths::round_half_away(x);
    for (std::size_t i = 0; i < 8; ++i) {
      const double v = values[k + i];
      INFO("x = " << v);
      REQUIRE(same_bits(rths::round_half_away(v), std::round(v)));
      REQUIRE(same_bits(rths::lane_of(r, i), rths::round_half_away(v)));
    }
  }
}

TEST_CASE("a value broadcast to every lane keeps its bits: -0, subnormals, inf, NaN payloads") {
  // A lane's operations must see the run alone's operands bit for bit; a broadcast computed as
  // 0 + x turned -0 into +0 (which then differs in a division by it, or in x - (-0)).
  for (const double x : {-0.0, 0.0, 5e-324, -5e-324, 1.0, -2.5, HUGE_VAL, -HUGE_VAL, std::nan("0x5a5a"), -std::nan("1")}) {
    const rths::Lanes<8> lanes(x);
    for (std::size_t i = 0; i < 8; ++i) CHECK(same_bits(rths::lane_of(lanes, i), x));
    const rths::Lanes<2> two(x);
    CHECK(same_bits(rths::lane_of(two, 1), x));
  }
}
