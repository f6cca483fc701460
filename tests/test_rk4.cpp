#include <catch2/catch.hpp>
#include <cmath>

#include "rths/numerics/rk4.hpp"

using namespace rths;

namespace {

/// Integrates the oscillator y'' = −ω² y, y(0) = 1, y'(0) = 0 to t = 1 with step h; returns the
/// error against cos(ωt).
double oscillator_error(double h) {
  const double omega = 2.0;
  std::vector<double> y = {1.0, 0.0};
  Rk4Workspace w(2);
  auto f = [&](Rk4Stage, std::span<const double> s, std::span<double> d) {
    d[0] = s[1];
    d[1] = -omega * omega * s[0];
  };
  const int steps = static_cast<int>(std::lround(1.0 / h));
  for (int i = 0; i < steps; ++i) rk4_step(f, h, y, w);
  return std::abs(y[0] - std::cos(omega * 1.0));
}

}  // namespace

TEST_CASE("RK4 converges at fourth order") {
  const double e1 = oscillator_error(0.05);
  const double e2 = oscillator_error(0.025);
  const double e3 = oscillator_error(0.0125);
  const double order12 = std::log2(e1 / e2);
  const double order23 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(order12 == Approx(4.0).margin(0.1));
  CHECK(order23 == Approx(4.0).margin(0.1));
}

TEST_CASE("RK4 evaluates the stages at 0, h/2, h/2, h and is exact for cubics in t") {
  std::vector<double> y = {0.0};
  Rk4Workspace w(1);
  std::vector<double> offsets;
  auto f = [&](Rk4Stage st, std::span<const double>, std::span<double> d) {
    offsets.push_back(st.offset_s);
    const double t = 0.3 + st.offset_s;
    d[0] = 3.0 * t * t;  // y = t³ − 0.3³
  };
  rk4_step(f, 0.1, y, w);
  REQUIRE(offsets.size() == 4);
  CHECK(offsets[0] == 0.0);
  CHECK(offsets[1] == 0.05);
  CHECK(offsets[2] == 0.05);
  CHECK(offsets[3] == 0.1);
  CHECK(y[0] == Approx(0.4 * 0.4 * 0.4 - 0.3 * 0.3 * 0.3).epsilon(1e-14));
}
