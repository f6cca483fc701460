#include "rths/control/kalman_gain.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace rths {
namespace {

/// Solves F P + P Fᵀ + W = 0 for symmetric 2×2 P (F Hurwitz) through its Kronecker form.
Eigen::Matrix2d solve_lyapunov(const Eigen::Matrix2d& f, const Eigen::Matrix2d& w) {
  Eigen::Matrix4d k = Eigen::Matrix4d::Zero();
  const Eigen::Matrix2d id = Eigen::Matrix2d::Identity();
  // vec(F P + P Fᵀ) = (I ⊗ F + F ⊗ I) vec(P), column-major vec.
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      k.block<2, 2>(2 * i, 2 * j) = id(i, j) * f + f(i, j) * id;
    }
  }
  const Eigen::Vector4d rhs = -Eigen::Map<const Eigen::Vector4d>(w.data());
  const Eigen::Vector4d x = k.fullPivLu().solve(rhs);
  Eigen::Matrix2d p = Eigen::Map<const Eigen::Matrix2d>(x.data());
  return 0.5 * (p + p.transpose());
}

}  // namespace

Eigen::Matrix2d kalman_riccati_residual(const Eigen::Matrix2d& a, const Eigen::Vector2d& b,
                                        const Eigen::RowVector2d& c, double q, double r,
                                        const Eigen::Matrix2d& p) {
  return a * p + p * a.transpose() - p * c.transpose() * c * p / r + b * q * b.transpose();
}

KalmanGainResult steady_state_kalman_gain(const Eigen::Matrix2d& a, const Eigen::Vector2d& b,
                                          const Eigen::RowVector2d& c, double q, double r) {
  if (!(q >= 0.0) || !std::isfinite(q)) throw std::invalid_argument("Kalman gain: Q must be >= 0 and finite");
  if (!(r > 0.0) || !std::isfinite(r)) throw std::invalid_argument("Kalman gain: R must be > 0 and finite");
  KalmanGainResult out;
  if (q == 0.0) {
    // A real 2×2 matrix is Hurwitz exactly when its trace is negative and its determinant
    // positive (Routh–Hurwitz on λ² − tr λ + det).
    if (!(a.trace() < 0.0 && a.determinant() > 0.0)) {
      throw std::invalid_argument("Kalman gain: Q = 0 needs a Hurwitz A for P = 0 to stabilise");
    }
    out.gain.setZero();
    out.covariance.setZero();
    return out;
  }
  // Hamiltonian of the dual (control) Riccati equation: [[Aᵀ, −Cᵀ R⁻¹ C], [−B Q Bᵀ, −A]].
  Eigen::Matrix4d h;
  h.topLeftCorner<2, 2>() = a.transpose();
  h.topRightCorner<2, 2>() = -c.transpose() * c / r;
  h.bottomLeftCorner<2, 2>() = -b * q * b.transpose();
  h.bottomRightCorner<2, 2>() = -a;
  Eigen::EigenSolver<Eigen::Matrix4d> es(h);
  if (es.info() != Eigen::Success) throw std::invalid_argument("Kalman gain: eigen-solver failed");
  Eigen::Matrix<std::complex<double>, 4, 2> stable;
  int n = 0;
  for (int i = 0; i < 4 && n < 2; ++i) {
    if (es.eigenvalues()(i).real() < 0.0) stable.col(n++) = es.eigenvectors().col(i);
  }
  if (n != 2) throw std::invalid_argument("Kalman gain: no stabilising Riccati solution");
  const Eigen::Matrix2cd u1 = stable.topRows<2>();
  const Eigen::Matrix2cd u2 = stable.bottomRows<2>();
  Eigen::Matrix2d p = (u2 * u1.inverse()).real();
  p = 0.5 * (p + p.transpose());
  // Newton–Kleinman: with L = P Cᵀ/R, solve (A − L C) P + P (A − L C)ᵀ + B Q Bᵀ + L R Lᵀ = 0.
  for (int it = 0; it < 4; ++it) {
    const Eigen::Vector2d l = p * c.transpose() / r;
    const Eigen::Matrix2d f = a - l * c;
    p = solve_lyapunov(f, b * q * b.transpose() + l * r * l.transpose());
  }
  out.covariance = p;
  out.gain = p * c.transpose() / r;
  return out;
}

}  // namespace rths
