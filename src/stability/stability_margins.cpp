#include "rths/stability/stability_margins.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

namespace rths {

bool StabilityOptions::IsValid(std::string* why) const {
  if (sweep_points < 16) {
    if (why) *why = fmt::format("sweep_points = {}: expected >= 16", sweep_points);
    return false;
  }
  return true;
}

namespace {

using Complex = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

/// D⁻¹ M D with D diagonal of powers of two (exact), rows' and columns' off-diagonal norms made
/// alike (Parlett and Reinsch's balancing, as LAPACK's xGEBAL): the loop's states span units from
/// N/s² to m, and without it the eigenvalues of its map lose most of their digits.
Eigen::MatrixXd balanced(Eigen::MatrixXd m, Eigen::VectorXd* scale = nullptr) {
  const auto n = m.rows();
  if (scale) *scale = Eigen::VectorXd::Ones(n);
  for (bool converged = false; !converged;) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = m.col(i).cwiseAbs().sum() - std::abs(m(i, i));
      const double r = m.row(i).cwiseAbs().sum() - std::abs(m(i, i));
      if (c == 0.0 || r == 0.0 || !std::isfinite(c) || !std::isfinite(r)) continue;
      double f = 1.0, cc = c, rr = r;
      while (cc < rr / 2.0) {
        cc *= 2.0;
        rr /= 2.0;
        f *= 2.0;
      }
      while (cc >= rr * 2.0) {
        cc /= 2.0;
        rr *= 2.0;
        f /= 2.0;
      }
      if ((cc + rr) < 0.95 * (c + r)) {
        converged = false;
        m.row(i) /= f;
        m.col(i) *= f;
        if (scale) (*scale)(i) *= f;
      }
    }
  }
  return m;
}

/// The eigenvalues of a real matrix, balanced first.
Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& m) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(balanced(m), false);
  return es.eigenvalues();
}

/// ρ, the dominant mode and the least-damped mode of the closed map's eigenvalues.
void modes(const Eigen::VectorXcd& eig, double dt, StabilityMargins& m) {
  double rho = 0.0, least_zeta = std::numeric_limits<double>::infinity();
  Complex dominant = 0.0;
  for (const Complex& l : eig) {
    const double r = std::abs(l);
    if (r > rho) {
      rho = r;
      dominant = l;
    }
    if (r == 0.0) continue;
    const Complex s = std::log(l) / dt;  // the continuous-time pole of this mode, 1/s
    const double zeta = -s.real() / std::abs(s);
    if (zeta < least_zeta) {
      least_zeta = zeta;
      m.least_damped_damping_ratio = zeta;
      m.least_damped_frequency_Hz = std::abs(s.imag()) / (2.0 * kPi);
    }
  }
  m.stability_margin_per_s = -std::log(rho) / dt;
  m.dominant_frequency_Hz = rho > 0.0 ? std::abs(std::arg(dominant)) / (2.0 * kPi * dt) : 0.0;
}

/// The open loop's frequency response G(e^jθ) = C (zI − A)⁻¹ B + D, with A = Q H Qᵀ in upper
/// Hessenberg form: each frequency costs one Hessenberg solve per input, O(n²).
class FrequencyResponse {
 public:
  explicit FrequencyResponse(const LinearisedLoop& loop) : held_(loop.held_command) {
    // Balanced first (A' = S⁻¹ A S, B' = S⁻¹ B, C' = C S): a Householder reduction of the
    // unbalanced map loses the small entries to the rounding of the largest.
    Eigen::VectorXd scale;
    const Eigen::MatrixXd a = balanced(loop.A, &scale);
    Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(a);
    h_ = hd.matrixH();
    const Eigen::MatrixXd q = hd.matrixQ();
    const Eigen::MatrixXd b = scale.cwiseInverse().asDiagonal() * loop.B;
    const Eigen::MatrixXd c = loop.C * scale.asDiagonal();
    if (held_) {
      cq_ = c.row(0) * q;
      qb_ = q.transpose() * (b * Eigen::Vector4d::Ones());
      d_ = Eigen::MatrixXd::Zero(1, 1);
    } else {
      cq_ = c * q;
      qb_ = q.transpose() * b;
      d_ = loop.D;
    }
    m_.resize(h_.rows(), h_.cols());
    x_.resize(qb_.rows(), qb_.cols());
  }

  /// The eigenvalue of largest modulus of G(e^jθ) (G itself for a held command).
  Complex dominant(double theta) {
    const Complex z = std::polar(1.0, theta);
    const auto n = h_.rows();
    m_ = -h_.cast<Complex>();
    m_.diagonal().array() += z;
    x_ = qb_.cast<Complex>();
    // Gaussian elimination of the subdiagonal, rows swapped where that pivots better.
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
      if (std::abs(m_(k + 1, k)) > std::abs(m_(k, k))) {
        m_.row(k).tail(n - k).swap(m_.row(k + 1).tail(n - k));
        x_.row(k).swap(x_.row(k + 1));
      }
      if (m_(k, k) == 0.0) continue;
      const Complex f = m_(k + 1, k) / m_(k, k);
      if (f == 0.0) continue;
      m_.row(k + 1).tail(n - k) -= f * m_.row(k).tail(n - k);
      x_.row(k + 1) -= f * x_.row(k);
    }
    for (Eigen::Index k = n - 1; k >= 0; --k) {
      if (k + 1 < n) x_.row(k) -= m_.row(k).tail(n - k - 1) * x_.bottomRows(n - k - 1);
      x_.row(k) /= m_(k, k);
    }
    const Eigen::MatrixXcd g = cq_.cast<Complex>() * x_ + d_.cast<Complex>();
    if (held_) return g(0, 0);
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(g, false);
    Complex best = 0.0;
    for (const Complex& mu : es.eigenvalues()) {
      if (std::abs(mu) > std::abs(best)) best = mu;
    }
    return best;
  }

 private:
  bool held_;
  Eigen::MatrixXd h_, cq_, qb_, d_;
  Eigen::MatrixXcd m_, x_;
};

/// The smallest delay (ticks) at which a mode reaches the unit circle: over the frequencies θ
/// where |μ(θ)| = 1, the delay arg(μ)/θ (arg in [0, 2π)). θ's grid: log-spaced over (0, π]
/// plus each open-loop pole's angle and its neighbours at ±(1 − |λ|), ±2(1 − |λ|); each
/// crossing refined by bisection.
void delay_margin(const LinearisedLoop& loop, const StabilityOptions& options, StabilityMargins& m) {
  const double dt = loop.dt_s;
  const double max_ticks = PlantParameters::kMaxCommandDelay_ms * 1e-3 / dt;
  FrequencyResponse response(loop);
  std::vector<double> grid;
  const double theta_min = 2.0 * kPi * 0.02 * dt;  // 0.02 Hz
  const int points = options.sweep_points;
  for (int i = 0; i < points; ++i) {
    grid.push_back(theta_min * std::pow(kPi / theta_min, static_cast<double>(i) / (points - 1)));
  }
  for (const Complex& l : eigenvalues_of(loop.A)) {
    const double theta = std::abs(std::arg(l));
    const double width = std::max(std::abs(1.0 - std::abs(l)), 1e-9);
    for (double k : {-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0}) {
      const double t = theta + k * width;
      if (t > theta_min && t <= kPi) grid.push_back(t);
    }
  }
  std::sort(grid.begin(), grid.end());
  std::vector<double> gap(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) gap[i] = std::abs(response.dominant(grid[i])) - 1.0;
  double best = std::numeric_limits<double>::infinity(), best_theta = kNaN;
  for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
    if (!((gap[i] > 0.0) != (gap[i + 1] > 0.0))) continue;
    double lo = grid[i], hi = grid[i + 1], g_lo = gap[i];
    for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double g = std::abs(response.dominant(mid)) - 1.0;
      if ((g > 0.0) == (g_lo > 0.0)) {
        lo = mid;
        g_lo = g;
      } else {
        hi = mid;
      }
    }
    const double theta = 0.5 * (lo + hi);
    double phase = std::arg(response.dominant(theta));
    if (phase < 0.0) phase += 2.0 * kPi;
    const double ticks = phase / theta;
    if (ticks < best && ticks <= max_ticks) {
      best = ticks;
      best_theta = theta;
    }
  }
  m.delay_margin_ms = best * dt * 1e3;
  m.delay_crossing_frequency_Hz = std::isfinite(best) ? best_theta / (2.0 * kPi * dt) : kNaN;
}

}  // namespace

StabilityMargins stability_margins(const LinearisedLoop& loop, const StabilityOptions& options) {
  StabilityMargins m;
  if (!loop.closed.allFinite() || loop.closed.rows() == 0) {
    m.stability_margin_per_s = -std::numeric_limits<double>::infinity();
    m.dominant_frequency_Hz = m.least_damped_frequency_Hz = m.least_damped_damping_ratio = kNaN;
    return m;
  }
  modes(eigenvalues_of(loop.closed), loop.dt_s, m);
  if (options.delay_margin) {
    if (m.stability_margin_per_s <= 0.0) {
      m.delay_margin_ms = 0.0;
    } else {
      delay_margin(loop, options, m);
    }
  }
  return m;
}

double spectral_radius_with_delay(const LinearisedLoop& loop, int delay_ticks) {
  if (delay_ticks <= 0) return eigenvalues_of(loop.closed).cwiseAbs().maxCoeff();
  // z = [s; o_{k−1}; …; o_{k−d}]: the plant sees c_k = o_{k−d}, o_k = C s_k + D c_k.
  const auto n = loop.A.rows();
  const Eigen::Index d = delay_ticks, p = 4;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + p * d, n + p * d);
  const Eigen::Index last = n + p * (d - 1);
  M.topLeftCorner(n, n) = loop.A;
  M.block(0, last, n, p) = loop.B;
  M.block(n, 0, p, n) = loop.C;
  M.block(n, last, p, p) += loop.D;
  for (Eigen::Index i = 1; i < d; ++i) M.block(n + p * i, n + p * (i - 1), p, p) = Eigen::MatrixXd::Identity(p, p);
  return eigenvalues_of(M).cwiseAbs().maxCoeff();
}

}  // namespace rths
