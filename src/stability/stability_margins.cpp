#include "rths/stability/stability_margins.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>
#include "util/not_a_number.hpp"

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

/// m without the rows and columns of the loop's constants (LinearisedLoop::constant_states): its
/// other eigenvalues are m's, since each constant's row is e_j.
Eigen::MatrixXd without_constants(const Eigen::MatrixXd& m, const std::vector<int>& constants) {
  if (constants.empty()) return m;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = 0; j < m.rows(); ++j) {
    if (std::find(constants.begin(), constants.end(), static_cast<int>(j)) == constants.end()) kept.push_back(j);
  }
  const auto n = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < n; ++k) out(i, k) = m(kept[static_cast<std::size_t>(i)], kept[static_cast<std::size_t>(k)]);
  }
  return out;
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

/// |w|² without std::norm, which libstdc++ computes as std::abs(w)² (hypot: a tenth of the delay
/// margin's time): the responses here are far from overflow.
double abs2(Complex w) { return w.real() * w.real() + w.imag() * w.imag(); }
double modulus(Complex w) { return std::sqrt(abs2(w)); }

/// 1/w as conj(w)/|w|² (C's complex division guards against overflow, at 5x the cost): w = z − λ
/// with z on the unit circle and λ a pole, |w| ≥ 1e-9 at every sweep point (delay_margin skips
/// the angle of a pole on the circle itself).
Complex inverse(Complex w) { return std::conj(w) / abs2(w); }

/// The eigenvalues of G(e^jθ) by modulus, largest first: one for a held command (G is 1×1), four
/// otherwise. The k-th largest modulus is a continuous function of θ (the eigenvalues are, and
/// order statistics of continuous functions are), so each k is one branch whose crossings of 1
/// the sweep finds, whichever eigenvalue it follows where two moduli cross.
struct Branches {
  std::array<Complex, 4> mu{};
  int count = 0;
};

Branches sorted_eigenvalues(const Eigen::Matrix4cd& g) {
  Branches b;
  Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(g, false);
  for (int i = 0; i < 4; ++i) b.mu[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
  b.count = 4;
  std::sort(b.mu.begin(), b.mu.end(), [](Complex x, Complex y) { return abs2(x) > abs2(y); });
  return b;
}

/// The dominant eigenvalue of a 4×4 complex matrix: power iteration from `v` (the previous
/// frequency's eigenvector, updated), to 1e-14 relative; nullopt when it does not settle in 200
/// steps (two eigenvalues of one modulus) or g v = 0.
std::optional<Complex> dominant_eigenvalue(const Eigen::Matrix4cd& g, Eigen::Vector4cd& v) {
  Complex mu = 0.0;
  for (int it = 0; it < 200; ++it) {
    Eigen::Vector4cd w = g * v;
    const double norm = w.norm();
    if (norm == 0.0) return std::nullopt;
    const Complex next = v.dot(w);  // Rayleigh quotient vᴴ g v (v has unit norm)
    v = w / norm;
    if (it > 0 && abs2(next - mu) <= 1e-28 * abs2(next)) return next;
    mu = next;
  }
  return std::nullopt;
}

/// The branches of a 4×4 G, cheaply where its other eigenvalues are far from the circle: the
/// dominant λ₁ by power iteration on G and on Gᴴ (its right and left eigenvectors v, w, warm
/// started), then G' = G − λ₁ v wᴴ/(wᴴv), whose eigenvalues are 0 and G's others, so that each of
/// those has modulus at most ‖G'‖_F (Schur). Where that bound is below 1/2 the other branches are
/// given as the bound (gap ≤ −1/2: no crossing); otherwise, and where the iteration does not
/// settle, the full eigensolver. The built-in continuous laws' G is of rank one at every
/// frequency (their four stage commands are one function of the state), so the solver is rare.
Branches branches_of(const Eigen::Matrix4cd& g, Eigen::Vector4cd& right, Eigen::Vector4cd& left) {
  const auto l1 = dominant_eigenvalue(g, right);
  const auto l1h = l1 ? dominant_eigenvalue(g.adjoint(), left) : std::nullopt;
  if (l1 && l1h && abs2(*l1h - std::conj(*l1)) <= 1e-20 * std::max(abs2(*l1), 1e-300)) {
    const Complex wv = left.dot(right);  // wᴴ v
    if (abs2(wv) > 1e-16) {
      const Eigen::Matrix4cd deflated = g - (*l1 / wv) * right * left.adjoint();
      const double bound = deflated.norm();
      if (bound < 0.5) {
        Branches b;
        b.mu = {*l1, Complex(bound), Complex(bound), Complex(bound)};
        b.count = 4;
        if (abs2(*l1) < bound * bound) return sorted_eigenvalues(g);  // λ₁ not the largest after all
        return b;
      }
    }
  }
  right = left = Eigen::Vector4cd::Constant(0.5);  // a fresh start at the next frequency
  return sorted_eigenvalues(g);
}

/// The open loop's frequency response G(e^jθ) = C (zI − A)⁻¹ B + D, on the balanced map
/// (A' = S⁻¹ A S, B' = S⁻¹ B, C' = C S: without it the small entries are lost to the rounding of
/// the largest). In modal form, G = Σ_i (C'v_i)(w_iᵀ B')/(z − λ_i) + D, O(n) a frequency, when
/// A' = V Λ V⁻¹ reproduces A' to 1e-10; else by a Hessenberg solve per input, O(n²).
class FrequencyResponse {
 public:
  explicit FrequencyResponse(const LinearisedLoop& loop) : held_(loop.held_command) {
    // States that nothing reads (a zero column of A and of C: a discrete controller's outputs,
    // overwritten before use) and the loop's constants (no input reaches them) are left out: G
    // does not depend on them, and their repeated eigenvalues would make the modal form
    // ill-conditioned.
    std::vector<Eigen::Index> kept;
    for (Eigen::Index j = 0; j < loop.A.cols(); ++j) {
      const bool constant = std::find(loop.constant_states.begin(), loop.constant_states.end(), static_cast<int>(j)) !=
                            loop.constant_states.end();
      const bool read = loop.A.col(j).cwiseAbs().maxCoeff() > 0.0 || loop.C.col(j).cwiseAbs().maxCoeff() > 0.0;
      if (read && !constant) kept.push_back(j);
    }
    const auto n = static_cast<Eigen::Index>(kept.size());
    Eigen::MatrixXd a0(n, n), b0(n, loop.B.cols()), c0(loop.C.rows(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      b0.row(i) = loop.B.row(kept[static_cast<std::size_t>(i)]);
      c0.col(i) = loop.C.col(kept[static_cast<std::size_t>(i)]);
      for (Eigen::Index j = 0; j < n; ++j) a0(i, j) = loop.A(kept[static_cast<std::size_t>(i)], kept[static_cast<std::size_t>(j)]);
    }
    Eigen::VectorXd scale;
    const Eigen::MatrixXd a = balanced(a0, &scale);
    Eigen::MatrixXd b = scale.cwiseInverse().asDiagonal() * b0;
    Eigen::MatrixXd c = c0 * scale.asDiagonal();
    if (held_) {
      b = (b * Eigen::Vector4d::Ones()).eval();
      c = c.row(0).eval();
      d_ = Eigen::MatrixXcd::Zero(1, 1);
    } else {
      d_ = loop.D.cast<Complex>();
    }
    Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
    const Eigen::MatrixXcd v = es.eigenvectors();
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(v);
    const Eigen::MatrixXcd w = lu.inverse();
    const Eigen::MatrixXcd rebuilt = v * es.eigenvalues().asDiagonal() * w;
    modal_ = w.allFinite() && (rebuilt - a.cast<Complex>()).norm() <= 1e-10 * a.norm();
    poles_ = es.eigenvalues();
    if (modal_) {
      // The residue of each pole, R_i = (C'v_i)(w_iᵀ B'), 1×1 or 4×4 (zero-padded, row-major). A
      // complex pair's two terms are one with real coefficients,
      //   R/(z − λ) + R̄/(z − λ̄) = (2 Re(R) z − 2 Re(R λ̄)) / ((z − λ)(z − λ̄)),
      // half the arithmetic a frequency.
      const Eigen::MatrixXcd left = c.cast<Complex>() * v, right = w * b.cast<Complex>();
      for (Eigen::Index i = 0; i < poles_.size(); ++i) {
        const Complex l = poles_(i);
        if (l.imag() < 0.0) continue;  // its pair's term, at the conjugate, has it
        Term t{l, {}, {}};
        for (Eigen::Index r = 0; r < left.rows(); ++r) {
          for (Eigen::Index k = 0; k < right.cols(); ++k) {
            const Complex res = left(r, i) * right(i, k);
            const auto e = static_cast<std::size_t>(4 * r + k);
            if (l.imag() == 0.0) {
              t.p[e] = res.real();
            } else {
              t.p[e] = 2.0 * res.real();
              t.q[e] = 2.0 * (res * std::conj(l)).real();
            }
          }
        }
        (l.imag() == 0.0 ? real_terms_ : pair_terms_).push_back(t);
      }
      for (Eigen::Index r = 0; r < d_.rows(); ++r) {
        for (Eigen::Index k = 0; k < d_.cols(); ++k) d_entries_[static_cast<std::size_t>(4 * r + k)] = d_(r, k).real();
      }
    } else {
      Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(a);
      h_ = hd.matrixH();
      const Eigen::MatrixXd q = hd.matrixQ();
      cq_ = c * q;
      qb_ = q.transpose() * b;
      m_.resize(h_.rows(), h_.cols());
      x_.resize(qb_.rows(), qb_.cols());
    }
  }

  /// The open loop's poles: the eigenvalues of A without its unread states.
  const Eigen::VectorXcd& poles() const { return poles_; }

  /// The eigenvalues of G(e^jθ), largest modulus first (G itself for a held command).
  Branches eigenvalues(double theta) {
    const Complex z = std::polar(1.0, theta);
    Eigen::Matrix4cd g = Eigen::Matrix4cd::Zero();
    if (modal_) {
      std::array<double, 16> re = d_entries_, im{};
      const std::size_t entries = held_ ? 1 : 16;
      for (const Term& t : real_terms_) {  // p/(z − λ)
        const Complex w = inverse(z - t.pole.real());
        for (std::size_t e = 0; e < entries; ++e) {
          re[e] += t.p[e] * w.real();
          im[e] += t.p[e] * w.imag();
        }
      }
      for (const Term& t : pair_terms_) {  // (p z − q)/((z − λ)(z − λ̄))
        const Complex w = inverse((z - t.pole) * (z - std::conj(t.pole))), zw = z * w;
        for (std::size_t e = 0; e < entries; ++e) {
          re[e] += t.p[e] * zw.real() - t.q[e] * w.real();
          im[e] += t.p[e] * zw.imag() - t.q[e] * w.imag();
        }
      }
      if (held_) return held(Complex(re[0], im[0]));
      for (int r = 0; r < 4; ++r) {
        for (int k = 0; k < 4; ++k) g(r, k) = Complex(re[static_cast<std::size_t>(4 * r + k)], im[static_cast<std::size_t>(4 * r + k)]);
      }
    } else {
      hessenberg_response(z);
      if (held_) return held(g_(0, 0));
      g = g_;
    }
    return branches_of(g, right_, left_);
  }

 private:
  static Branches held(Complex g) {
    Branches b;
    b.mu[0] = g;
    b.count = 1;
    return b;
  }

  /// g_ = C' Q (zI − H)⁻¹ Qᵀ B' + D: Gaussian elimination of the subdiagonal (rows swapped
  /// where that pivots better), then back substitution.
  void hessenberg_response(Complex z) {
    const auto n = h_.rows();
    m_ = -h_.cast<Complex>();
    m_.diagonal().array() += z;
    x_ = qb_.cast<Complex>();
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
    g_ = cq_.cast<Complex>() * x_ + d_;
  }

  bool held_, modal_ = false;
  Eigen::MatrixXcd d_, g_;
  Eigen::VectorXcd poles_;
  /// A real pole's term p/(z − λ), or a complex pair's (p z − q)/((z − λ)(z − λ̄)) (λ: the pole
  /// with Im > 0); p, q row-major 4×4, the first entry alone for a held command.
  struct Term {
    Complex pole;
    std::array<double, 16> p, q;
  };
  std::vector<Term> real_terms_, pair_terms_;  // modal form
  std::array<double, 16> d_entries_{};         // D, row-major (0 for a held command)
  Eigen::MatrixXd h_, cq_, qb_;    // Hessenberg form
  Eigen::MatrixXcd m_, x_;
  Eigen::Vector4cd right_ = Eigen::Vector4cd::Constant(0.5), left_ = Eigen::Vector4cd::Constant(0.5);  // branches_of's
};

/// The smallest delay (ticks) added to the plant's own at which a mode reaches the unit circle:
/// over the frequencies θ where an eigenvalue μ of G(e^jθ) has |μ| = 1, the total delay
/// (arg(μ) + 2πm)/θ (arg in [0, 2π)) less the plant's own. Every branch (the k-th largest
/// modulus, Branches) is followed. θ's grid: log-spaced over (0, π] plus each open-loop pole's
/// angle and its neighbours at ±(1 − |λ|)/2, ±(1 − |λ|), ±2(1 − |λ|); a cell whose ends a branch
/// leaves on one side of 1 is split where the parabola through its ends and midpoint comes
/// closer to 1 than half the nearer end (two crossings inside one cell), down to 2⁻¹² of the
/// cell; each crossing is refined by regula falsi (Illinois) to 1e-12 relative in θ.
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
  for (const Complex& l : response.poles()) {
    if (l.imag() < 0.0) continue;  // its conjugate gives the same angle
    const double theta = std::abs(std::arg(l));
    const double width = std::max(std::abs(1.0 - std::abs(l)), 1e-9);
    for (double k : {-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0}) {
      const double t = theta + k * width;
      if (k == 0.0 && width <= 1e-9) continue;  // a pole on the circle: not at its own angle
      if (t > theta_min && t <= kPi) grid.push_back(t);
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  // |μ_k(θ)| − 1 of branch k.
  const auto gap = [](const Branches& b, int k) { return modulus(b.mu[static_cast<std::size_t>(k)]) - 1.0; };
  std::vector<Branches> at(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) at[i] = response.eigenvalues(grid[i]);
  const int branches = at.empty() ? 0 : at.front().count;

  double best = std::numeric_limits<double>::infinity(), best_theta = kNaN;
  // A crossing of branch k between lo (gap g_lo) and hi (g_hi): regula falsi with the Illinois
  // modification (the end kept twice has its value halved; bisection when a step leaves the
  // bracket), then the delay it gives.
  const auto crossing = [&](double lo, double hi, double g_lo, double g_hi, int k) {
    int side = 0;
    for (int it = 0; it < 100 && hi - lo > 1e-12 * hi; ++it) {
      double mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
      const double g = gap(response.eigenvalues(mid), k);
      if (g == 0.0) {
        lo = hi = mid;
        break;
      }
      if ((g > 0.0) == (g_lo > 0.0)) {
        lo = mid;
        g_lo = g;
        if (side == -1) g_hi /= 2.0;
        side = -1;
      } else {
        hi = mid;
        g_hi = g;
        if (side == 1) g_lo /= 2.0;
        side = 1;
      }
    }
    const double theta = 0.5 * (lo + hi);
    // arg(μ) in [−1e-9, 2π − 1e-9): at a loop on the stability boundary the crossing's phase is 0
    // up to rounding, and a phase of −1e-12 taken as 2π − 1e-12 would lose the margin's 0 for
    // the next crossing (2π/θ ticks on).
    double phase = std::arg(response.eigenvalues(theta).mu[static_cast<std::size_t>(k)]);
    if (phase < -1e-9) phase += 2.0 * kPi;
    // Total delays (phase + 2πm)/θ put a root on the circle; the plant's own d0 ticks are in the
    // loop already, so the margin is the smallest of them minus d0 that is >= 0 (to rounding).
    const double own = loop.delay_ticks;
    const double turns = std::max(0.0, std::ceil((own * theta - phase) / (2.0 * kPi) - 1e-9));
    const double ticks = std::max(0.0, (phase + 2.0 * kPi * turns) / theta - own);
    if (ticks < best && ticks <= max_ticks) {
      best = ticks;
      best_theta = theta;
    }
  };
  // Cell [a, b] of branch k, its ends on one side of 1, g_m at its midpoint: split while the
  // parabola through the ends and the midpoint dips towards 1 within the cell (depth: the
  // halvings left).
  const auto search_cell = [&](auto&& self, double a, double b, double g_a, double g_m, double g_b, int k,
                               int depth) -> void {
    const double mid = 0.5 * (a + b);
    if ((g_m > 0.0) != (g_a > 0.0)) {  // two crossings: one in each half
      crossing(a, mid, g_a, g_m, k);
      crossing(mid, b, g_m, g_b, k);
      return;
    }
    if (depth == 0) return;
    // The parabola's extremum (u in half cells from the midpoint) and its value.
    const double curvature = g_a - 2.0 * g_m + g_b, slope = 0.5 * (g_b - g_a);
    double extremum = g_m;
    if (curvature != 0.0 && std::abs(slope) < std::abs(curvature)) extremum = g_m - 0.5 * slope * slope / curvature;
    const double nearer = std::min(std::abs(g_a), std::abs(g_b));
    if ((extremum > 0.0) == (g_a > 0.0) && std::abs(extremum) >= 0.5 * nearer) return;
    const double q1 = 0.5 * (a + mid), q3 = 0.5 * (mid + b);
    self(self, a, mid, g_a, gap(response.eigenvalues(q1), k), g_m, k, depth - 1);
    self(self, mid, b, g_m, gap(response.eigenvalues(q3), k), g_b, k, depth - 1);
  };
  for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
    const Branches mid = response.eigenvalues(0.5 * (grid[i] + grid[i + 1]));
    for (int k = 0; k < branches; ++k) {
      const double g_a = gap(at[i], k), g_b = gap(at[i + 1], k);
      if ((g_a > 0.0) != (g_b > 0.0)) {
        crossing(grid[i], grid[i + 1], g_a, g_b, k);
      } else {
        search_cell(search_cell, grid[i], grid[i + 1], g_a, gap(mid, k), g_b, k, 12);
      }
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
  modes(eigenvalues_of(without_constants(loop.closed, loop.constant_states)), loop.dt_s, m);
  if (options.delay_margin) {
    if (m.stability_margin_per_s <= 0.0) {
      m.delay_margin_ms = 0.0;
    } else {
      delay_margin(loop, options, m);
    }
  }
  return m;
}

void record_stability_margins(const StructureCase& structure, double dt_s, const PlantParameters& plant,
                              const Controller& controller, Fidelity fidelity, RunRecord& run) noexcept {
  try {
    LinearisationOptions o;
    o.fidelity = fidelity;
    const LinearisedLoop loop = linearise_loop(structure, dt_s, plant, controller, o);
    const auto m = stability_margins(loop);
    run.stability_margin_per_s = m.stability_margin_per_s;
    run.delay_margin_ms = m.delay_margin_ms;
    run.margin_basis = margin_basis_of(loop);
  } catch (...) {  // the analysis is a by-product of the run: its failure is NaN margins
    run.stability_margin_per_s = run.delay_margin_ms = kNaN;
    run.margin_basis = margin_basis::kUnknown;
  }
}

double spectral_radius_with_delay(const LinearisedLoop& loop, int delay_ticks) {
  const Eigen::MatrixXd m = closed_with_delay(loop, loop.delay_ticks + delay_ticks);
  return eigenvalues_of(without_constants(m, loop.constant_states)).cwiseAbs().maxCoeff();
}

}  // namespace rths
