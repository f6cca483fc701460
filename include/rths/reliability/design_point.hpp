// The design point (FORM): the most probable failure point, u* = argmin ‖u‖ subject to
// g(u) ≤ 0 (NLopt's COBYLA, derivative-free: g is a simulation), its reliability index β = ‖u*‖
// (negative when the mean point fails) and the first-order estimate P_f ≈ Φ(−β).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rths/reliability/limit_state_model.hpp"

namespace rths {

struct DesignPointOptions {
  std::uint32_t budget = 200;  ///< evaluations of g, ≥ 10
  double tolerance = 1e-6;     ///< relative tolerance on u*
  bool IsValid(std::string* why) const;
};

struct DesignPointResult {
  std::vector<double> u;     ///< u*
  double beta = 0.0;         ///< ±‖u*‖
  double probability = 0.0;  ///< Φ(−β)
  double g = 0.0;            ///< g(u*)
  std::uint64_t runs = 0;
  bool converged = false;    ///< NLopt stopped on its tolerance, not its budget
  std::string message;
};

DesignPointResult design_point(LimitStateModel& model, const DesignPointOptions& options);

}  // namespace rths
