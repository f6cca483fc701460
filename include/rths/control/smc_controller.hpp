// The sliding mode controller of Li et al. for the RTHS benchmark, as implemented in its
// authors' model (docs/model.md §6). Every block is continuous and integrated with the plant.
#pragma once

#include <Eigen/Core>
#include <string>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/numerics/exact_divisor.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Reduced plant G_pr(s) = a/(s² + b̄ s + c̄) · (1 + d s)/(1 + e s). Law, with τ = dt:
///   targets:   x1d, x2d, dx2d = G_pl(x_d), G_pl(v_d), G_pl(a_d),  G_pl(s) = (1 + 2τs)/(1 + τs)
///   estimator: x̂' = A x̂ + B u + L (x_m − x̂1),  A = [[0, 1], [−c̄, −b̄]], B = [0, 1]ᵀ
///   law:       ū = b̄ x̂2 + c̄ x̂1 + dx2d − λ(x̂2 − x2d),  k = b̃|x̂2| + c̃|x̂1| + η
///              Φ' = b̃|x2d| + c̃|x1d| + η − λΦ,  k̄ = k − Φ',  E = x̂2 − x2d + λ(x̂1 − x1d)
///              sat = sign(E) if |E| ≥ Φ else E/Φ,  u = ū − k̄·sat
///              (no boundary layer: sat = sign(E), Φ' = 0, k̄ = k)
///   command:   y_gc = (1 + e s)/(a (1 + d s)) · u = (e/(d a)) u + ((1 − e/d)/a) w,  w' = (u − w)/d
/// L is the steady-state Kalman gain for process noise Q on u and measurement noise R
/// (L = 0 at Q = 0, the paper's choice).
/// Continuous states (7): the three lead-filter states, x̂1 (m), x̂2 (m/s), Φ (m/s) and the
/// command filter's state. No discrete states. Logged: x̂1, x̂2, u, Φ, E, x1d; x̂1 is the
/// tracking estimate.
class SmcController final : public Controller, public BuiltForLoopStep {
 public:
  struct Options {
    double a = 53354.0;             ///< reduced-plant gain a, s⁻² (DC gain a/c̄ = 0.98 m/m)
    double b_bar_per_s = 221.64;    ///< b̄, s⁻¹
    double c_bar_per_s2 = 54290.0;  ///< c̄, s⁻²
    double d_s = 1.0595e-4;         ///< zero time constant d, s (> 0)
    double e_s = 2.1072e-2;         ///< pole time constant e, s (> 0)
    double b_uncertainty = 0.36;    ///< b̃ = b_uncertainty · b̄, dimensionless (≥ 0)
    double c_uncertainty = 0.1;     ///< c̃ = c_uncertainty · c̄, dimensionless (≥ 0)
    double lambda_per_s = 188.0;    ///< sliding-surface slope λ, s⁻¹ (> 0)
    double eta = 0.1;               ///< reaching gain η, m/s² (≥ 0)
    bool boundary_layer = true;     ///< false: sat = sign(E)
    double kalman_q = 0.0;          ///< process noise intensity Q on u (≥ 0); 0 → L = 0
    double kalman_r_m2 = 2.56e-10;  ///< measurement noise R, m² (> 0)
    double lead_tau_s = 0.0;        ///< τ of G_pl, s; 0 means the loop's dt

    /// False (with `why` naming the study key and value) for invalid values.
    bool IsValid(std::string* why) const;
  };

  /// The study keys: a, b_bar, c_bar, d, e, b_uncertainty, c_uncertainty, lambda, eta,
  /// boundary_layer, kalman_q, kalman_r, lead_tau; absent ones keep the defaults above.
  static const OptionsSchema<Options>& schema();
  /// The registry entry "smc" (controller_registry.hpp).
  static ControllerType type();

  /// Throws std::invalid_argument with IsValid's message for invalid options.
  SmcController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "smc"; }
  static constexpr int kNumContinuousStates = 7;
  int num_continuous_states() const override { return kNumContinuousStates; }
  double evaluate(const ControllerInputs& in, std::span<const double> xc,
                  std::span<const double> xd, std::span<double> dxc) const override;
  std::vector<SignalInfo> signal_info() const override;
  void signals(const ControllerInputs& in, std::span<const double> xc,
               std::span<const double> xd, std::span<double> out) const override;
  int tracking_estimate_signal() const override { return 0; }

  const Options& options() const { return options_; }
  double built_for_dt_s() const override { return dt_s_; }
  const Eigen::Vector2d& estimator_gain() const { return l_; }

  /// The law's intermediate values at one evaluation (for signals and tests).
  template <class L>
  struct LaneLawTerms {
    L x1d, x2d, dx2d;  // compensated targets (m, m/s, m/s²)
    L u;               // adjusted command to the reduced plant, m/s²
    L phi_rate;        // Φ'
    L e;               // compact error E, m/s
  };
  using LawTerms = LaneLawTerms<double>;
  LawTerms law(const ControllerInputs& in, std::span<const double> xc) const;

  /// The law for any lane type (rths/numerics/lanes.hpp): evaluate() and the batched kernel
  /// both run it, so a lane of a batch computes what one run computes.
  template <class L>
  RTHS_INLINE LaneLawTerms<L> law_lanes(const LaneInputs<L>& in, std::span<const L> xc) const {
    const auto& o = options_;
    LaneLawTerms<L> t;
    // G_pl(s) = (1 + 2τs)/(1 + τs) = 2 − 1/(1 + τs): output 2·input − low-pass state.
    t.x1d = 2.0 * in.x_d_m - xc[kLeadX];
    t.x2d = 2.0 * in.v_d_mps - xc[kLeadV];
    t.dx2d = 2.0 * in.a_d_mps2 - xc[kLeadA];
    const L x1 = xc[kXhat1];
    const L x2 = xc[kXhat2];
    const L phi = xc[kPhi];
    const L u_bar = o.b_bar_per_s * x2 + o.c_bar_per_s2 * x1 + t.dx2d - o.lambda_per_s * (x2 - t.x2d);
    const L k = b_tilde_ * abs_of(x2) + c_tilde_ * abs_of(x1) + o.eta;
    t.e = x2 - t.x2d + o.lambda_per_s * (x1 - t.x1d);
    L sat = sign_of(t.e);
    L k_bar = k;
    t.phi_rate = L(0.0);
    if (o.boundary_layer) {
      t.phi_rate = b_tilde_ * abs_of(t.x2d) + c_tilde_ * abs_of(t.x1d) + o.eta - o.lambda_per_s * phi;
      k_bar = k - t.phi_rate;
      sat = select(abs_of(t.e) < phi, t.e / phi, sat);
    }
    t.u = u_bar - k_bar * sat;
    return t;
  }

  /// Command y_gc (m) and the state derivatives, for any lane type. Every derivative is
  /// computed before the first is stored: for one lane (double) a store to dxc could otherwise
  /// change, for all the compiler knows, the options read after it, so it would read them again.
  template <class L>
  RTHS_INLINE L evaluate_lanes(const LaneInputs<L>& in, std::span<const L> xc, std::span<L> dxc) const {
    const auto& o = options_;
    const LaneLawTerms<L> t = law_lanes(in, xc);
    const L lead_x = tau_s_.divide(in.x_d_m - xc[kLeadX]);
    const L lead_v = tau_s_.divide(in.v_d_mps - xc[kLeadV]);
    const L lead_a = tau_s_.divide(in.a_d_mps2 - xc[kLeadA]);
    const L innovation = in.x_m_m - xc[kXhat1];
    const L xhat1 = xc[kXhat2] + l_(0) * innovation;
    const L xhat2 = -o.c_bar_per_s2 * xc[kXhat1] - o.b_bar_per_s * xc[kXhat2] + t.u + l_(1) * innovation;
    // (1 + e s)/(a (1 + d s)) = (e/(d a)) + ((1 − e/d)/a)/(1 + d s): multiplications by
    // coefficients computed once (numerics version 2), no division in the chain.
    const L command_filter = (t.u - xc[kCommandFilter]) * inv_d_per_s_;
    const L y_gc = u_gain_ * t.u + filter_gain_ * xc[kCommandFilter];
    dxc[kLeadX] = lead_x;
    dxc[kLeadV] = lead_v;
    dxc[kLeadA] = lead_a;
    dxc[kXhat1] = xhat1;
    dxc[kXhat2] = xhat2;
    dxc[kPhi] = t.phi_rate;
    dxc[kCommandFilter] = command_filter;
    return y_gc;
  }

  /// The tracking estimate x̂1, m.
  template <class L>
  RTHS_INLINE L tracking_estimate_lanes(std::span<const L> xc) const {
    return xc[kXhat1];
  }

 private:
  static constexpr int kLeadX = 0, kLeadV = 1, kLeadA = 2, kXhat1 = 3, kXhat2 = 4, kPhi = 5,
                       kCommandFilter = 6;
  Options options_;
  double dt_s_;         // the loop step it was built for (τ = dt unless lead_tau), s
  ExactDivisor tau_s_;  // the lead filters' time constant τ, s (lead_tau, else dt)
  double b_tilde_, c_tilde_;
  double inv_d_per_s_;               // 1/d, 1/s
  double u_gain_, filter_gain_;       // the command's e/(d·a) and (1 − e/d)/a, s²
  Eigen::Vector2d l_;
};

}  // namespace rths
