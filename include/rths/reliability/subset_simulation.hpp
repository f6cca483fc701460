// Subset simulation (Au & Beck 2001, Probabilistic Engineering Mechanics 16: 263–277): the
// failure probability as a product of conditional probabilities of nested events
// {g ≤ b_1} ⊃ {g ≤ b_2} ⊃ … ⊃ {g ≤ 0}, each threshold b_j the p0-quantile of the previous level's
// samples, each level's samples grown by Markov chains from the previous level's seeds.
//
// Level 0: N independent standard normal points. Level j: the N·p0 points with the smallest g
// are seeds; each grows a chain of 1/p0 states by the component-wise modified Metropolis
// algorithm (Au & Beck §5: per component a candidate ξ = u + σ z, accepted with probability
// min(1, φ(ξ)/φ(u)); the candidate point accepted when its g ≤ b_j, else the chain repeats its
// state), which keeps the standard normal distribution conditioned on {g ≤ b_j} invariant. The
// chains advance in lockstep: each step evaluates one candidate per chain in one call of the
// model (the engine runs them through the batched kernel). The estimate stops at the first
// level whose p0-quantile is ≤ 0: P_f = p0^(m) · N_f / N.
//
// Its coefficient of variation: δ² = Σ_j δ_j², δ_j² = (1 − p_j)/(N p_j) · (1 + γ_j), γ_0 = 0 and
// γ_j = 2 Σ_{τ=1}^{Ns−1} (1 − τ/Ns) ρ_j(τ) from the correlation of the failure indicator along
// the chains (Au & Beck eqs. 27–29); the levels' correlation is neglected, as is usual (δ is then
// an approximation, slightly low).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rths/reliability/limit_state_model.hpp"

namespace rths {

struct SubsetOptions {
  std::uint64_t samples_per_level = 1000;  ///< N, ≥ 10; N·p0 and 1/p0 must be whole numbers
  double conditional_probability = 0.1;    ///< p0, in (0, 0.5]
  std::uint32_t max_levels = 10;           ///< levels beyond level 0, ≥ 1
  std::uint64_t seed = 1;                  ///< every draw is a pure function of (seed, level, chain, step)
  double proposal_std = 1.0;               ///< σ of the component-wise proposal, > 0
  bool IsValid(std::string* why) const;
};

struct SubsetLevel {
  double threshold = 0.0;                ///< b_j (the last level: 0)
  double conditional_probability = 0.0;  ///< p_j
  double acceptance_rate = 0.0;          ///< of the chains' candidates (level 0: 1)
  double gamma = 0.0;                    ///< the chain correlation factor γ_j
  /// The level's points (N × d) and their g, for figures.
  std::vector<double> u, g;
};

struct SubsetResult {
  double probability = 0.0;  ///< P_f (0 when the last level found no failure)
  double cov = 0.0;          ///< δ, NaN when P_f = 0
  std::uint64_t runs = 0;    ///< evaluations of g
  std::vector<SubsetLevel> levels;
  bool converged = false;    ///< a level's quantile reached 0 (false: max_levels ran out)
  std::string message;       ///< how it ended
};

SubsetResult subset_simulation(LimitStateModel& model, const SubsetOptions& options);

}  // namespace rths
