#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <complex>
#include <limits>

#include "rths/control/amb_controller.hpp"
#include "rths/control/converters.hpp"
#include "rths/control/digital_filter.hpp"
#include "rths/control/tustin_filter.hpp"
#include "rths/numerics/exact_divisor.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/types.hpp"

using namespace rths;

TEST_CASE("A/D clips to ±3.8 then quantizes to 2⁻¹⁸, and D/A quantizes then clips") {
  const ConverterOptions o;
  const double q = std::ldexp(1.0, -18);
  CHECK(analog_to_digital(0.0, o) == 0.0);
  CHECK(analog_to_digital(1.4 * q, o) == q);
  CHECK(analog_to_digital(1.6 * q, o) == 2 * q);
  CHECK(analog_to_digital(2.5 * q, o) == 3 * q);    // halves away from zero
  CHECK(analog_to_digital(-2.5 * q, o) == -3 * q);
  CHECK(analog_to_digital(12.0, o) == std::round(3.8 / q) * q);
  CHECK(analog_to_digital(-12.0, o) == -std::round(3.8 / q) * q);
  CHECK(digital_to_analog(12.0, o) == 3.8);          // clipped after quantizing
  // Quantizing first matters: 3.8 + 0.3q rounds up to 3.8 + 0.8q, then clips to 3.8 (clipping
  // first would give the multiple of q below 3.8).
  CHECK(digital_to_analog(3.8 + 0.3 * q, o) == 3.8);
  CHECK(digital_to_analog(-3.8 - 0.3 * q, o) == -3.8);
  CHECK(analog_to_digital(3.8 + 0.3 * q, o) == std::round(3.8 / q) * q);
  CHECK(digital_to_analog(-3.8000001, o) == std::round(-3.8000001 / q) * q);  // within range after quantizing
  CHECK(digital_to_analog(0.123456789, o) == std::round(0.123456789 / q) * q);
}

TEST_CASE("a power-of-two resolution quantizes by its reciprocal with the bits of the division") {
  // u / 2^-18 and u · 2^18 are the same exact scaling: the Converter's multiplication must give
  // what the division gives, for ordinary, tiny, huge and half-way values.
  CHECK(is_exact_power_of_two(std::ldexp(1.0, -18)));
  CHECK(is_exact_power_of_two(4.0));
  CHECK_FALSE(is_exact_power_of_two(1e-3));
  CHECK_FALSE(is_exact_power_of_two(3.0));
  CHECK_FALSE(is_exact_power_of_two(std::ldexp(1.0, -1070)));  // subnormal: 1/x overflows
  CHECK_FALSE(is_exact_power_of_two(0.0));
  for (const double resolution : {std::ldexp(1.0, -18), 1e-3, 0.3}) {
    const Converter c(ConverterOptions{1e300, resolution});
    std::uint64_t state = 88172645463325252ULL;  // xorshift: arbitrary bit patterns
    for (int i = 0; i < 20000; ++i) {
      state ^= state << 13;
      state ^= state >> 7;
      state ^= state << 17;
      const double u = std::ldexp(static_cast<double>(state >> 11) * 0x1p-53 - 0.5, static_cast<int>(state % 80) - 60);
      const double by_division = std::round(u / resolution) * resolution;
      INFO("resolution " << resolution << ", u = " << u);
      CHECK(std::bit_cast<std::uint64_t>(c.quantize(u)) == std::bit_cast<std::uint64_t>(by_division));
    }
    for (const double steps : {0.5, 1.5, -2.5, 1e6 + 0.5}) {
      const double u = steps * resolution;
      CHECK(c.quantize(u) == std::round(u / resolution) * resolution);
    }
  }
}

TEST_CASE("Tustin's discretisation equals the continuous response at the pre-warped frequency") {
  // G(e^{jωT}) of Tustin = G_c(j (2/T) tan(ωT/2)), exactly.
  const double dt = kDt_s;
  const double b1 = 50.83163360273612, b0 = 8570.397339444286, a0 = 8570.397339444286;
  const TustinFilter lead(b1, b0, 1.0, a0, dt);
  for (double f_Hz : {0.5, 10.0, 100.0, 800.0, 1900.0}) {
    const double w = 2 * M_PI * f_Hz;
    const std::complex<double> zinv = std::exp(std::complex<double>(0.0, -w * dt));
    const auto discrete = (lead.n0() + lead.n1() * zinv) / (1.0 + lead.d1() * zinv);
    const std::complex<double> s(0.0, 2.0 / dt * std::tan(w * dt / 2.0));
    const auto continuous = (b1 * s + b0) / (s + a0);
    INFO(f_Hz << " Hz");
    CHECK(std::abs(discrete - continuous) < 1e-12 * std::abs(continuous));
  }
}

TEST_CASE("the Tustin PI's step response is Kp + Ki·dt·(k + 1/2)") {
  const double dt = kDt_s;
  const TustinFilter pi(2.0, 95.0, 1.0, 0.0, dt);
  double state = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double y = pi.step(1.0, state);
    REQUIRE(y == Approx(2.0 + 95.0 * dt * (k + 0.5)).epsilon(1e-12));
  }
}

TEST_CASE("the Tustin lead filter's step response settles at its DC gain") {
  const TustinFilter lead(50.83163360273612, 8570.397339444286, 1.0, 8570.397339444286, kDt_s);
  double state = 0.0;
  const double first = lead.step(1.0, state);
  CHECK(first == Approx(lead.n0()));
  CHECK(first > 1.0);  // phase lead: overshoots at once
  double y = first;
  for (int k = 0; k < 200; ++k) y = lead.step(1.0, state);
  CHECK(y == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("ExactDivisor multiplies by a power of two's reciprocal with the division's bits, and divides otherwise") {
  // SMC's lead filters divide by τ = dt = 2⁻¹² three times a stage; the divisor must give the
  // division's bits for every u: ordinary, subnormal, overflowing, ±0, ±inf, NaN, one lane or 8.
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  for (const double d : {std::ldexp(1.0, -12), std::ldexp(1.0, -18), 4.0, std::ldexp(1.0, 1000), 1e-3, 0.3, 3.0}) {
    const ExactDivisor divisor(d);
    std::uint64_t state = 0x2545F4914F6CDD1DULL;  // xorshift: arbitrary bit patterns, every exponent
    for (int i = 0; i < 40000; ++i) {
      state ^= state << 13;
      state ^= state >> 7;
      state ^= state << 17;
      const double u = std::bit_cast<double>(state);
      INFO("d = " << d << ", u = " << u);
      if (std::isnan(u)) {
        CHECK(std::isnan(divisor.divide(u)));
      } else {
        REQUIRE(bits(divisor.divide(u)) == bits(u / d));
      }
    }
    for (const double u : {0.0, -0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), 1.0 / 3.0}) {
      CHECK(bits(divisor.divide(u)) == bits(u / d));
      Lanes<8> lanes(u);
      set_lane(lanes, 3, -u * 0.75);
      const Lanes<8> q = divisor.divide(lanes);
      CHECK(bits(lane_of(q, 0)) == bits(u / d));
      CHECK(bits(lane_of(q, 3)) == bits(-u * 0.75 / d));
    }
    CHECK(divisor.divisor() == d);
  }
}
