// Worst case: the point of a box in standard normal space, [−a, a]^d, that minimises g (NLopt:
// DIRECT-L, deterministic, over most of the budget, then BOBYQA from its best point): the worst
// plant within a stated uncertainty, e.g. a = 3 for "3-sigma" or a = Φ⁻¹(1 − q) for the
// quantile box [q, 1 − q] of every parameter.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rths/reliability/limit_state_model.hpp"

namespace rths {

struct WorstCaseOptions {
  double half_width = 3.0;      ///< a > 0
  std::uint32_t budget = 300;   ///< evaluations of g, ≥ 20
  double global_share = 0.7;    ///< of the budget for DIRECT-L, in (0, 1)
  bool IsValid(std::string* why) const;
};

struct WorstCaseResult {
  std::vector<double> u;  ///< the worst point found
  double g = 0.0;         ///< g there (≤ 0: the box holds a failing plant)
  std::uint64_t runs = 0;
};

WorstCaseResult worst_case(LimitStateModel& model, const WorstCaseOptions& options);

}  // namespace rths
