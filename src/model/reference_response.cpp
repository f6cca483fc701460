#include "rths/model/reference_response.hpp"

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

namespace rths {

FirstOrderHoldModel FirstOrderHoldModel::of(const StructureCase& structure, double dt_s) {
  const Matrix3 m_inv = structure.mass_kg.inverse();
  Matrix6 a = Matrix6::Zero();
  a.topRightCorner<3, 3>().setIdentity();
  a.bottomLeftCorner<3, 3>() = -m_inv * structure.stiffness_N_per_m;
  a.bottomRightCorner<3, 3>() = -m_inv * structure.damping_Ns_per_m;
  Vector6 b = Vector6::Zero();
  b.tail<3>() = -Vector3::Ones();  // −M⁻¹ M ι

  // exp([[A dt, b dt, 0], [0, 0, 1], [0, 0, 0]]) = [[Φ, Γ₀, Γ₁], [0, 1, 1], [0, 0, 1]].
  Eigen::Matrix<double, 8, 8> aug = Eigen::Matrix<double, 8, 8>::Zero();
  aug.topLeftCorner<6, 6>() = a * dt_s;
  aug.block<6, 1>(0, 6) = b * dt_s;
  aug(6, 7) = 1.0;
  const Eigen::Matrix<double, 8, 8> e = aug.exp();
  FirstOrderHoldModel out;
  out.phi = e.topLeftCorner<6, 6>();
  out.gamma0 = e.block<6, 1>(0, 6);
  out.gamma1 = e.block<6, 1>(0, 7);
  return out;
}

ReferenceResponse compute_reference_response(const StructureCase& structure,
                                             std::span<const double> a_g_half_steps, double dt_s) {
  const auto model = FirstOrderHoldModel::of(structure, dt_s);
  const std::size_t n_ticks = (a_g_half_steps.size() + 1) / 2;
  ReferenceResponse out(n_ticks);
  const std::array floors = {out.floor_displacement_m(0), out.floor_displacement_m(1), out.floor_displacement_m(2)};
  Vector6 z = Vector6::Zero();
  for (std::size_t k = 0; k < n_ticks; ++k) {
    for (int f = 0; f < kNumFloors; ++f) floors[static_cast<std::size_t>(f)][k] = z(f);
    if (k + 1 == n_ticks) break;
    const double a_k = a_g_half_steps[2 * k];
    const double a_next = a_g_half_steps[2 * k + 2];
    z = model.phi * z + model.gamma0 * a_k + model.gamma1 * (a_next - a_k);
  }
  return out;
}

}  // namespace rths
