// The simulated part of the partitioned structure (docs/model.md §1):
//   M_N x'' + C_N x' + K_N x = −M ι a_g − e₁ f_fb,
// with M_N = M − M_E etc., where M_E, C_E, K_E are zero but for entry (1,1) = m_e, c_e, k_e.
#pragma once

#include <span>

#include "rths/model/structure_case.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/numerics/lanes.hpp"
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
  const Matrix3& minus_minv_k() const { return minv_k_; }  ///< −M_N⁻¹ K_N, 1/s²
  const Matrix3& minus_minv_c() const { return minv_c_; }  ///< −M_N⁻¹ C_N, 1/s
  const Vector3& ground_input() const { return b_ground_; }  ///< −M_N⁻¹ M ι
  const Vector3& force_input() const { return b_force_; }    ///< −M_N⁻¹ e₁, 1/kg

 private:
  Matrix3 m_n_, c_n_, k_n_;
  Matrix3 minv_k_;    // −M_N⁻¹ K_N
  Matrix3 minv_c_;    // −M_N⁻¹ C_N
  Vector3 b_ground_;  // −M_N⁻¹ M ι
  Vector3 b_force_;   // −M_N⁻¹ e₁
};

/// The loop's form of NumericalSubstructure, generic over the lane type L (lanes.hpp): lane i
/// holds the substructure of plant i (k_e and c_e set the (1,1) entries). The matrix–vector
/// products are written out in the order Eigen 3.4 evaluates NumericalSubstructure::
/// accelerations for Matrix3 (rows 1 and 2: (a·x + b·y) + c·z; row 3: a·x + (b·y + c·z)), so that
/// every lane type gives the same bits as rths 0.1.
template <class L>
class StructureDynamics {
 public:
  static constexpr int kNumStates = kStructureStates;

  StructureDynamics(const StructureCase& reference, std::span<const PlantParameters> plants) {
    for (std::size_t lane = 0; lane < LaneCount<L>::value; ++lane) {
      const NumericalSubstructure n(reference, plants[lane < plants.size() ? lane : 0]);
      const Matrix3& minv_k = n.minus_minv_k();
      const Matrix3& minv_c = n.minus_minv_c();
      const Vector3& b_ground = n.ground_input();
      const Vector3& b_force = n.force_input();
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          set_lane(minv_k_[i][j], lane, minv_k(i, j));
          set_lane(minv_c_[i][j], lane, minv_c(i, j));
        }
        set_lane(b_ground_[i], lane, b_ground(i));
        set_lane(b_force_[i], lane, b_force(i));
      }
    }
  }

  /// Acceleration of floor i relative to the ground, m/s².
  RTHS_INLINE L acceleration(int i, std::span<const L, kNumStates> z, double a_g_mps2, const L& f_fb_N) const {
    const auto& k = minv_k_[i];
    const auto& c = minv_c_[i];
    const L kx = i < 2 ? (k[0] * z[0] + k[1] * z[1]) + k[2] * z[2] : k[0] * z[0] + (k[1] * z[1] + k[2] * z[2]);
    const L cv = i < 2 ? (c[0] * z[3] + c[1] * z[4]) + c[2] * z[5] : c[0] * z[3] + (c[1] * z[4] + c[2] * z[5]);
    return ((kx + cv) + b_ground_[i] * a_g_mps2) + b_force_[i] * f_fb_N;
  }

  /// Writes dz/dt and returns x1'' (the target acceleration a_d), m/s².
  RTHS_INLINE L derivative(std::span<const L, kNumStates> z, double a_g_mps2, const L& f_fb_N, std::span<L, kNumStates> dz) const {
    const L a0 = acceleration(0, z, a_g_mps2, f_fb_N);
    const L a1 = acceleration(1, z, a_g_mps2, f_fb_N);
    const L a2 = acceleration(2, z, a_g_mps2, f_fb_N);
    dz[0] = z[3];
    dz[1] = z[4];
    dz[2] = z[5];
    dz[3] = a0;
    dz[4] = a1;
    dz[5] = a2;
    return a0;
  }

 private:
  L minv_k_[3][3], minv_c_[3][3], b_ground_[3], b_force_[3];
};

}  // namespace rths
