#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <cmath>
#include <span>

#include "rths/model/ground_motion.hpp"
#include "rths/model/reference_response.hpp"
#include "rths/simulation/scenario.hpp"

using namespace rths;

namespace {

/// Independent check: classical RK4 written here, with 16 sub-steps per tick and a_g linear
/// between ticks (the first-order hold the exact solution assumes).
std::vector<Vector3> integrate_independently(const StructureCase& s, std::span<const double> a_half,
                                             double dt, std::size_t n_ticks) {
  const Matrix3 minv = s.mass_kg.inverse();
  auto f = [&](const Vector6& z, double ag) {
    Vector6 dz;
    dz.head<3>() = z.tail<3>();
    dz.tail<3>() = -minv * (s.damping_Ns_per_m * z.tail<3>() + s.stiffness_N_per_m * z.head<3>()) -
                   Vector3::Ones() * ag;
    return dz;
  };
  const int sub = 16;
  const double h = dt / sub;
  std::vector<Vector3> out;
  Vector6 z = Vector6::Zero();
  for (std::size_t k = 0; k < n_ticks; ++k) {
    out.push_back(z.head<3>());
    if (k + 1 == n_ticks) break;
    const double a0 = a_half[2 * k];
    const double a1 = a_half[2 * k + 2];
    for (int i = 0; i < sub; ++i) {
      auto ag = [&](double tau) { return a0 + (a1 - a0) * tau / dt; };
      const double t = i * h;
      const Vector6 k1 = f(z, ag(t));
      const Vector6 k2 = f(z + 0.5 * h * k1, ag(t + 0.5 * h));
      const Vector6 k3 = f(z + 0.5 * h * k2, ag(t + 0.5 * h));
      const Vector6 k4 = f(z + h * k3, ag(t + h));
      z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("the exact reference response matches an independent fine-step integration") {
  for (int c : {1, 4}) {
    const auto s = StructureCase::benchmark(c);
    const auto motion = GroundMotion::benchmark("el-centro");
    auto a_half = motion.sample_half_steps(0.4, kDt_s);
    const std::size_t n_ticks = 8 * 4096 + 1;  // the first 8 s hold the strong motion's onset
    a_half.resize(2 * (n_ticks - 1) + 1);
    const auto exact = compute_reference_response(s, a_half, kDt_s);
    const auto check = integrate_independently(s, a_half, kDt_s, n_ticks);
    double peak = 0.0, err = 0.0;
    for (std::size_t k = 0; k < n_ticks; ++k) {
      for (int f = 0; f < 3; ++f) {
        peak = std::max(peak, std::abs(check[k](f)));
        err = std::max(err, std::abs(exact.floor_displacement_m(f)[k] - check[k](f)));
      }
    }
    INFO("case " << c << " peak " << peak << " max error " << err);
    REQUIRE(peak > 1e-3);
    CHECK(err < 1e-9 * peak);
  }
}

TEST_CASE("the first-order-hold model reproduces a ramp's static response exactly in the limit") {
  // a_g = constant a: the steady state is x = −K⁻¹ M ι a; the discrete model must converge to it.
  const auto s = StructureCase::benchmark(1);
  const auto m = FirstOrderHoldModel::of(s, kDt_s);
  Vector6 z = Vector6::Zero();
  for (int k = 0; k < 4096 * 20; ++k) z = m.phi * z + m.gamma0 * 1.0;
  const Vector3 expected = -s.stiffness_N_per_m.inverse() * (s.mass_kg * Vector3::Ones());
  CHECK((z.head<3>() - expected).norm() < 1e-9 * expected.norm());
}
