// ASMC, the adaptive sliding mode controller of Li et al. (lihongweiseu/ASMC, vRTHS_ASMC.slx;
// docs/model.md §15): NSMC's law with the plant model α̂ estimated on line by a bounded-gain
// forgetting least-squares estimator, and a Kalman filter whose model follows α̂. Every block is
// continuous and integrated with the plant by the loop's RK4, as the authors' model is by ode4.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/li_sliding_law.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Law (li_sliding_law.hpp) with α = α̂ = Ψ̂ + [z1, z2]:
///   filter:     F(s) = z1/(s² + z2 s + z1) on u and on x_m (states ξ_u, ξ_u', ξ_m, ξ_m')
///   regression: y = z1 x_m − F(u),  W = −[F(x_m), s F(x_m)]
///   estimator:  Ψ̂' = −P Wᵀ (W Ψ̂ − y),  P' = θ P − P Wᵀ W P,  θ = θ0 (1 − ‖P‖₂/k0)
///               Ψ̂(0) = [c̄ − z1, b̄ − z2],  P(0) = k0 I
///   Kalman:     x̂' = A(α̂) x̂ + B u + K (x_m − x̂1),  K = Π Cᵀ/R,
///               Π' = A Π + Π Aᵀ − Π Cᵀ C Π/R (Q = 0),  Π(0) = π0 I,  A(α̂) = [[0, 1], [−α̂1, −α̂2]]
///               (Π taken as 0 once under its floor, Options::kalman_floor_m2)
///   law:        as NSMC, with α̂ in place of [c̄, b̄]; command y_gc = (1 + e s)/(a (1 + d s)) u
/// (The Kalman Filter block of the authors' model is time-varying because its A is an input:
/// it integrates Π. P and Π are symmetric and kept as their three entries.)
/// Continuous states (19): lead (3), x̂1, x̂2, Φ, w, ξ_u, ξ_u', ξ_m, ξ_m', Ψ̂ (2), P (3), Π (3).
/// Logged: x̂1, x̂2, u, Φ, E, x0d, α̂1, α̂2, K1; x̂1 is the tracking estimate.
class AsmcController final : public Controller, public BuiltForLoopStep, public LinearisableController {
 public:
  struct Options {
    LiSlidingOptions law;           ///< the sliding law's constants (c̄, b̄ give α̂(0))
    double z1_per_s2 = 1600.0;      ///< F's z1, s⁻² (> 0)
    double z2_per_s = 2.0;          ///< F's z2, s⁻¹ (> 0)
    double theta0_per_s = 10.0;     ///< forgetting rate θ0, s⁻¹ (≥ 0; Main_ANSMC.m's 10)
    double k0 = 1e6;                ///< bound on ‖P‖ and P(0) = k0 I (> 0)
    double kalman_p0_m2 = 1e-10;    ///< Π(0) = π0 I, m² (≥ 0)
    double kalman_r_m2 = 2.56e-10;  ///< measurement noise R, m² (> 0)
    /// Π's floor, m² (≥ 0; 0: none): while |Π11| + |Π22| is under it, the law takes Π, so K and
    /// Π', as 0. With Q = 0, Π decays towards 0, and its decay can stall in a cycle among
    /// subnormal numbers (x · 0.95 rounds back to x there), whose arithmetic ran ASMC 1.8x slower
    /// over most of a record (El Centro, cases 1, 2 and 4). Under 1e-200 m², K's term in x̂' is below 1e-180 m/s, far
    /// under the last bit of x̂2: the floor changes no command (tested). NaN is never under it.
    double kalman_floor_m2 = 1e-200;

    bool IsValid(std::string* why) const;
  };

  static const OptionsSchema<Options>& schema();
  /// The registry entry "asmc".
  static ControllerType type();

  AsmcController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "asmc"; }
  static constexpr int kNumContinuousStates = 19;
  int num_continuous_states() const override { return kNumContinuousStates; }
  void initialize(std::span<double> xc, std::span<double> xd) const override;
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override;
  std::vector<SignalInfo> signal_info() const override;
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override;
  int tracking_estimate_signal() const override { return 0; }

  const Options& options() const { return options_; }
  double built_for_dt_s() const override { return dt_s_; }
  /// The idealised ASMC is NSMC with the same law (α frozen at α̂(0) = [c̄, b̄], the Kalman gain at
  /// its rest value 0): at rest W = 0, so Ψ̂' = 0 to first order and the adaptive loop's map has
  /// unit eigenvalues whatever the plant; the margins are those of the loop as the test starts.
  bool linear_law() const override { return false; }
  std::unique_ptr<Controller> idealised() const override;
  bool frozen_adaptation() const override { return true; }

  /// Command y_gc (m) and the state derivatives, for any lane type.
  template <class L>
  RTHS_INLINE L evaluate_lanes(const LaneInputs<L>& in, std::span<const L> xc, std::span<L> dxc) const {
    const auto& o = options_;
    const L alpha1 = xc[kPsi1] + o.z1_per_s2, alpha2 = xc[kPsi2] + o.z2_per_s;
    const LiSlidingTerms<L> t = terms(in, xc, alpha1, alpha2);
    L d[kNumContinuousStates];
    d[0] = law_.lead_rate(in.x_d_m, xc[0]);
    d[1] = law_.lead_rate(in.v_d_mps, xc[1]);
    d[2] = law_.lead_rate(in.a_d_mps2, xc[2]);
    // The Kalman filter with the model α̂ and gain K = Π Cᵀ/R.
    const auto [pi11, pi12, pi22] = covariance(xc);
    const L gain1 = pi11 * inv_r_, gain2 = pi12 * inv_r_;  // K = Π Cᵀ/R
    const L innovation = in.x_m_m - xc[kXhat1];
    d[kXhat1] = xc[kXhat2] + gain1 * innovation;
    d[kXhat2] = -alpha1 * xc[kXhat1] - alpha2 * xc[kXhat2] + t.u + gain2 * innovation;
    d[kPhi] = t.phi_rate;
    d[kCommandFilter] = law_.command_filter_rate(t.u, xc[kCommandFilter]);
    d[kPi11] = 2.0 * pi12 - pi11 * gain1;
    d[kPi12] = pi22 - alpha1 * pi11 - alpha2 * pi12 - pi12 * gain1;
    d[kPi22] = -2.0 * (alpha1 * pi12 + alpha2 * pi22) - pi12 * gain2;
    // F on u and on x_m: ξ'' = z1 (input − ξ) − z2 ξ'.
    d[kFu] = xc[kFu + 1];
    d[kFu + 1] = o.z1_per_s2 * (t.u - xc[kFu]) - o.z2_per_s * xc[kFu + 1];
    d[kFm] = xc[kFm + 1];
    d[kFm + 1] = o.z1_per_s2 * (in.x_m_m - xc[kFm]) - o.z2_per_s * xc[kFm + 1];
    // The bounded-gain forgetting estimator.
    const L y = o.z1_per_s2 * in.x_m_m - xc[kFu];
    const L w1 = -xc[kFm], w2 = -xc[kFm + 1];
    const L residual = w1 * xc[kPsi1] + w2 * xc[kPsi2] - y;  // W Ψ̂ − y
    const L p11 = xc[kP11], p12 = xc[kP12], p22 = xc[kP22];
    const L pw1 = p11 * w1 + p12 * w2, pw2 = p12 * w1 + p22 * w2;  // P Wᵀ
    d[kPsi1] = -pw1 * residual;
    d[kPsi2] = -pw2 * residual;
    const L half_sum = 0.5 * (p11 + p22), half_diff = 0.5 * (p11 - p22);
    const L norm = half_sum + sqrt_of(half_diff * half_diff + p12 * p12);  // ‖P‖₂ (P symmetric)
    const L theta = o.theta0_per_s * (1.0 - norm * inv_k0_);
    d[kP11] = theta * p11 - pw1 * pw1;
    d[kP12] = theta * p12 - pw1 * pw2;
    d[kP22] = theta * p22 - pw2 * pw2;
    const L y_gc = law_.command(t.u, xc[kCommandFilter]);
    store(d, dxc);
    return y_gc;
  }
  template <class L>
  RTHS_INLINE L tracking_estimate_lanes(std::span<const L> xc) const {
    return xc[kXhat1];
  }

 private:
  /// dxc = d, one store per state (a loop here becomes a block copy through memory).
  template <class L>
  RTHS_INLINE static void store(const L (&d)[kNumContinuousStates], std::span<L> dxc) {
    [&]<std::size_t... I>(std::index_sequence<I...>) { ((dxc[I] = d[I]), ...); }(std::make_index_sequence<kNumContinuousStates>{});
  }
  static constexpr int kXhat1 = 3, kXhat2 = 4, kPhi = 5, kCommandFilter = 6, kFu = 7, kFm = 9, kPsi1 = 11,
                       kPsi2 = 12, kP11 = 13, kP12 = 14, kP22 = 15, kPi11 = 16, kPi12 = 17, kPi22 = 18;
  /// Π's entries as the law takes them: 0 under the floor.
  template <class L>
  RTHS_INLINE std::array<L, 3> covariance(std::span<const L> xc) const {
    const auto spent = abs_of(xc[kPi11]) + abs_of(xc[kPi22]) < options_.kalman_floor_m2;
    return {select(spent, L(0.0), xc[kPi11]), select(spent, L(0.0), xc[kPi12]), select(spent, L(0.0), xc[kPi22])};
  }
  template <class L>
  RTHS_INLINE LiSlidingTerms<L> terms(const LaneInputs<L>& in, std::span<const L> xc, const L& alpha1,
                                      const L& alpha2) const {
    return law_.law<L>(in.x_d_m, in.v_d_mps, in.a_d_mps2, xc[0], xc[1], xc[2], alpha1, alpha2, xc[kXhat1], xc[kXhat2], xc[kPhi]);
  }

  Options options_;
  double dt_s_;
  LiSlidingLaw law_;
  double inv_r_;   // 1/R, 1/m²
  double inv_k0_;  // 1/k0
};

}  // namespace rths
