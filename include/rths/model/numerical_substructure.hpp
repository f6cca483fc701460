// The simulated part of the partitioned structure (BENCHMARK.md §1):
//   M_N x'' + C_N x' + K_N x = −M ι a_g − e₁ f_fb,
// with M_N = M − M_E etc., where M_E, C_E, K_E are zero but for entry (1,1) = m_e, c_e, k_e.
#pragma once

#include <span>

#include "rths/model/structure_case.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/types.hpp"

namespace rths {

/// State z = [x1, x2, x3, x1', x2', x3'] (m, m/s), floor displacements relative to the ground.
/// Inputs: ground acceleration a_g (m/s²), measured specimen force f_fb (N, delayed one sample
/// by the loop). Outputs for the transfer system: x_d = x1, v_d = x1', a_d = x1''.
class NumericalSubstructure {
 public:
  static constexpr int kNumStates = kStructureStates;

  /// Partitions `reference` with the specimen of `plant` (its m_e, c_e, k_e).
  NumericalSubstructure(const StructureCase& reference, const PlantParameters& plant);

  /// Floor accelerations relative to the ground, m/s².
  Vector3 accelerations(std::span<const double, kNumStates> z, double a_g_mps2,
                        double f_fb_N) const {
    const Eigen::Map<const Vector3> x(z.data());
    const Eigen::Map<const Vector3> v(z.data() + 3);
    return minv_k_ * x + minv_c_ * v + b_ground_ * a_g_mps2 + b_force_ * f_fb_N;
  }

  /// Writes dz/dt and returns x1'' (the target acceleration a_d), m/s².
  double derivative(std::span<const double, kNumStates> z, double a_g_mps2, double f_fb_N,
                    std::span<double, kNumStates> dz) const {
    const Vector3 a = accelerations(z, a_g_mps2, f_fb_N);
    dz[0] = z[3];
    dz[1] = z[4];
    dz[2] = z[5];
    dz[3] = a(0);
    dz[4] = a(1);
    dz[5] = a(2);
    return a(0);
  }

  const Matrix3& mass_kg() const { return m_n_; }
  const Matrix3& damping_Ns_per_m() const { return c_n_; }
  const Matrix3& stiffness_N_per_m() const { return k_n_; }

 private:
  Matrix3 m_n_, c_n_, k_n_;
  Matrix3 minv_k_;    // −M_N⁻¹ K_N
  Matrix3 minv_c_;    // −M_N⁻¹ C_N
  Vector3 b_ground_;  // −M_N⁻¹ M ι
  Vector3 b_force_;   // −M_N⁻¹ e₁
};

}  // namespace rths
