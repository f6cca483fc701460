#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <complex>

#include "rths/plant/transfer_system.hpp"

using namespace rths;
using cd = std::complex<double>;

namespace {

/// The linear model the simulation integrates, probed through TransferSystem::derivative (the
/// hot-path function itself) with the exact a2·x' term, away from the force limit.
void linearise(const PlantParameters& p, Eigen::Matrix<double, 5, 5>& a, Eigen::Matrix<double, 5, 1>& b) {
  const TransferSystem plant(p);
  std::array<double, 5> s{}, ds{};
  for (int j = 0; j < 5; ++j) {
    s.fill(0.0);
    s[j] = 1e-9;  // small, so that 1e-9 N of force is far from the limit
    plant.derivative(s, 0.0, plant.a2_N_per_m() * s[TransferSystem::kVelocity], ds);
    for (int i = 0; i < 5; ++i) a(i, j) = ds[i] / 1e-9;
  }
  s.fill(0.0);
  plant.derivative(s, 1e-9, 0.0, ds);
  for (int i = 0; i < 5; ++i) b(i) = ds[i] / 1e-9;
}

/// The fifth-order transfer function y_gc → x (SMC paper Eq. 1), written from the block
/// diagram: a1β0·g / [(m s² + c s + k)(s + a3)(s² + β1 s + β2) + a2 s (s² + β1 s + β2) + a1β0].
cd polynomial_model(const PlantParameters& p, cd s) {
  const cd valve = s * s + p.beta1_per_s * s + p.beta2_per_s2;
  const cd specimen = p.specimen_mass_kg * s * s + p.specimen_damping_Ns_per_m() * s + p.specimen_stiffness_N_per_m;
  return p.a1_beta0 * p.command_gain /
         (specimen * (s + p.a3_per_s) * valve + p.a2_N_per_m * s * valve + p.a1_beta0);
}

}  // namespace

TEST_CASE("the plant's frequency response equals the fifth-order model at several frequencies") {
  PlantParameters nominal;
  PlantParameters perturbed;
  perturbed.a3_per_s = 1.7;
  perturbed.beta1_per_s = 430.0;
  perturbed.beta2_per_s2 = 1.02e5;
  perturbed.specimen_stiffness_N_per_m = 1.1e6;
  for (const auto& p : {nominal, perturbed}) {
    Eigen::Matrix<double, 5, 5> a;
    Eigen::Matrix<double, 5, 1> b;
    linearise(p, a, b);
    for (double f_Hz : {0.1, 1.0, 5.0, 20.0, 50.0, 150.0, 400.0}) {
      const cd s(0.0, 2.0 * M_PI * f_Hz);
      const Eigen::Matrix<cd, 5, 5> m = s * Eigen::Matrix<cd, 5, 5>::Identity() - a.cast<cd>();
      const Eigen::Matrix<cd, 5, 1> x = m.partialPivLu().solve(b.cast<cd>());  // (full pivoting would take pivots ~1e-13 of the largest as zero)
      const cd g_state = x(TransferSystem::kDisplacement);
      const cd g_poly = polynomial_model(p, s);
      INFO("f = " << f_Hz << " Hz: state space " << g_state << ", polynomial " << g_poly);
      CHECK(std::abs(g_state - g_poly) < 1e-9 * std::abs(g_poly));
    }
  }
  // Sanity of the model itself: near-unit DC gain (gain·a1β0/(a1β0 + a3 k β2) ≈ 1.0261·0.9995).
  PlantParameters p;
  CHECK(std::abs(polynomial_model(p, cd(0.0, 0.0))) == Approx(1.0261 * 2.1283e13 / (2.1283e13 + 3.3 * 1.19e6 * 9.9976e4)));
}

TEST_CASE("only the force acting on the specimen is clipped at the limit") {
  PlantParameters p;
  const TransferSystem plant(p);
  std::array<double, 5> s{0.0, 0.0, 20000.0, 0.0, 0.0}, ds{};
  plant.derivative(s, 0.0, 0.0, ds);
  CHECK(ds[TransferSystem::kVelocity] == Approx(8900.0 / 29.13));
  CHECK(ds[TransferSystem::kForce] == Approx(-3.3 * 20000.0));  // the actuator state is not clipped
  CHECK(plant.at_force_limit(8900.0));
  CHECK_FALSE(plant.at_force_limit(8899.0));
  CHECK(plant.clipped_force(-1e5) == -8900.0);
}

TEST_CASE("plant parameters are validated with the field named") {
  PlantParameters p;
  std::string why;
  CHECK(p.IsValid(&why));
  p.a3_per_s = -0.5;  // allowed: the benchmark does not truncate
  CHECK(p.IsValid(&why));
  p.specimen_stiffness_N_per_m = -1.0;
  CHECK_FALSE(p.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("specimen_stiffness_N_per_m"));
  p = PlantParameters{};
  p.beta1_per_s = std::numeric_limits<double>::infinity();
  CHECK_FALSE(p.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("beta1_per_s is not finite"));
}
