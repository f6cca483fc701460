#include "rths/model/numerical_substructure.hpp"

#include <Eigen/LU>

namespace rths {

NumericalSubstructure::NumericalSubstructure(const StructureCase& reference,
                                             const PlantParameters& plant) {
  m_n_ = reference.mass_kg;
  c_n_ = reference.damping_Ns_per_m;
  k_n_ = reference.stiffness_N_per_m;
  m_n_(0, 0) -= plant.specimen_mass_kg;
  c_n_(0, 0) -= plant.specimen_damping_Ns_per_m();
  k_n_(0, 0) -= plant.specimen_stiffness_N_per_m;
  const Matrix3 m_inv = m_n_.inverse();
  minv_k_ = -m_inv * k_n_;
  minv_c_ = -m_inv * c_n_;
  b_ground_ = -m_inv * (reference.mass_kg * Vector3::Ones());
  b_force_ = -m_inv.col(0);
}

}  // namespace rths
