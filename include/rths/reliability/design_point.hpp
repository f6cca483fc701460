// The design point (FORM): the most probable failure point, u* = argmin ‖u‖ subject to
// g(u) ≤ 0, by the Hasofer–Lind–Rackwitz–Fiessler iteration (u ← the point of the linearised
// limit state nearest the origin, steps at most 1) with central-difference gradients — the 2d + 1
// points of an iteration in one call of the model, so the engine runs them in parallel — whose
// step is halved, down to min_step, each time the iteration settles. (Forward differences of a
// fixed step 0.5 settled where u is parallel to a gradient biased by the curvature: on a curved
// limit state, a point of g = 0 that is not the nearest.) Its
// reliability index β = ‖u*‖ (negative when the mean point fails) and the first-order estimate
// P_f ≈ Φ(−β). u* is the nearest evaluated point on the failure side.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rths/reliability/limit_state_model.hpp"

namespace rths {

struct DesignPointOptions {
  std::uint32_t budget = 200;  ///< evaluations of g, ≥ 10
  double tolerance = 1e-4;     ///< stop when a step moves u by less than this (relative to ‖u‖, at least 1)
  /// First central-difference step in u, > 0: large enough that the converters' quantisation and
  /// the loop's discrete events do not dominate the difference (the engine's g is smooth only at
  /// scales well above them).
  double step = 0.5;
  /// The smallest step the refinement halves down to, in (0, step].
  double min_step = 0.0625;
  bool IsValid(std::string* why) const;
};

struct DesignPointResult {
  std::vector<double> u;     ///< u*
  double beta = 0.0;         ///< ±‖u*‖
  double probability = 0.0;  ///< Φ(−β)
  double g = 0.0;            ///< g(u*)
  std::uint64_t runs = 0;
  bool converged = false;    ///< the iteration met its tolerance with g(u) ≈ 0, within the budget
  std::string message;
};

DesignPointResult design_point(LimitStateModel& model, const DesignPointOptions& options);

}  // namespace rths
