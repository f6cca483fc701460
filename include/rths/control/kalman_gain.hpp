// Steady-state Kalman gain of a continuous-time second-order model, from the filter Riccati
// equation. Used by the SMC's state estimator (docs/model.md §6).
#pragma once

#include <Eigen/Core>

namespace rths {

struct KalmanGainResult {
  Eigen::Vector2d gain;         ///< L = P Cᵀ R⁻¹
  Eigen::Matrix2d covariance;   ///< P, the stabilising solution (symmetric, ≥ 0)
};

/// For x' = A x + B (u + w), y = C x + v with white w (intensity Q ≥ 0) and v (intensity
/// R > 0), solves A P + P Aᵀ − P Cᵀ R⁻¹ C P + B Q Bᵀ = 0 for the stabilising P.
/// Q = 0 with A Hurwitz gives P = 0 and L = 0 (the estimator runs open loop).
/// Method: the stable invariant subspace of the Hamiltonian, then Newton–Kleinman refinement.
/// Throws std::invalid_argument for Q < 0, R ≤ 0, or when no stabilising solution exists.
KalmanGainResult steady_state_kalman_gain(const Eigen::Matrix2d& a, const Eigen::Vector2d& b,
                                          const Eigen::RowVector2d& c, double q, double r);

/// The left-hand side of the Riccati equation at P, for checking a solution.
Eigen::Matrix2d kalman_riccati_residual(const Eigen::Matrix2d& a, const Eigen::Vector2d& b,
                                        const Eigen::RowVector2d& c, double q, double r,
                                        const Eigen::Matrix2d& p);

}  // namespace rths
