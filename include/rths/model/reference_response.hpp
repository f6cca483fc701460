// The exact response of the unpartitioned reference structure to the same sampled a_g
// (docs/model.md §1): the 6-state model discretised exactly with a first-order hold on a_g.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "rths/huge_page_allocator.hpp"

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

class ReferenceResponse {
 public:
  /// Zero displacements at n_ticks ticks.
  explicit ReferenceResponse(std::size_t n_ticks = 0) : n_ticks_(n_ticks), values_(kNumFloors * n_ticks, 0.0) {}

  std::size_t num_ticks() const { return n_ticks_; }
  /// Reference floor displacement x_r(f+1), f = 0..2, relative to the ground at each tick, m.
  std::span<const double> floor_displacement_m(int f) const { return {values_.data() + offset(f), n_ticks_}; }
  std::span<double> floor_displacement_m(int f) { return {values_.data() + offset(f), n_ticks_}; }

 private:
  std::size_t offset(int f) const { return static_cast<std::size_t>(f) * n_ticks_; }
  std::size_t n_ticks_;
  TickSeries values_;  // the floors one after the other, in one buffer (whole huge pages)
};

/// `a_g_half_steps` is the sampled excitation at j·dt/2 (GroundMotion::sample_half_steps); its
/// tick values (even j) drive the model. Starts at rest.
ReferenceResponse compute_reference_response(const StructureCase& structure,
                                             std::span<const double> a_g_half_steps, double dt_s);

}  // namespace rths
