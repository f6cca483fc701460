// The exact response of the unpartitioned reference structure to the same sampled a_g
// (BENCHMARK.md §1): the 6-state model discretised exactly with a first-order hold on a_g.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "rths/model/structure_case.hpp"
#include "rths/types.hpp"

namespace rths {

/// Exact zero-initial-state discretisation of z' = A z + b a_g with a_g linear between ticks:
///   z_{k+1} = Φ z_k + Γ₀ a_k + Γ₁ (a_{k+1} − a_k),
/// where [Φ Γ₀ Γ₁] come from one matrix exponential of the augmented 8×8 matrix.
struct FirstOrderHoldModel {
  Matrix6 phi;
  Vector6 gamma0;
  Vector6 gamma1;
  static FirstOrderHoldModel of(const StructureCase& structure, double dt_s);
};

struct ReferenceResponse {
  /// Reference floor displacements x_r1..x_r3 relative to the ground at each tick, m.
  std::array<std::vector<double>, kNumFloors> floor_displacement_m;
};

/// `a_g_half_steps` is the sampled excitation at j·dt/2 (GroundMotion::sample_half_steps); its
/// tick values (even j) drive the model. Starts at rest.
ReferenceResponse compute_reference_response(const StructureCase& structure,
                                             std::span<const double> a_g_half_steps, double dt_s);

}  // namespace rths
