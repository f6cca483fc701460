// NSMC, the sliding mode controller with a fixed plant model of Li et al.'s adaptive sliding mode
// study (lihongweiseu/ASMC, vRTHS_NSMC.slx; docs/model.md §15). Every block is continuous and
// integrated with the plant by the loop's RK4, as the authors' model is by ode4.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/li_sliding_law.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Law (li_sliding_law.hpp), with α = [c̄, b̄] fixed:
///   targets:   x0d, x1d, x2d = G_pl(x_d), G_pl(v_d), G_pl(a_d),  G_pl(s) = (1 + 2τs)/(1 + τs)
///   estimator: x̂' = A x̂ + B u + L (x_m − x̂1),  A = [[0, 1], [−α1, −α2]], B = [0, 1]ᵀ
///   law:       E = x̂2 − x1d + λ(x̂1 − x0d),  û = α1 x̂1 + α2 x̂2 + x2d − λ(x̂2 − x1d)
///              Φ' = η + ᾱ1|x̂1| + ᾱ2|x̂2| − λ1 Φ,  u = û − λ1 Φ sat(E/Φ)
///   command:   y_gc = (1 + e s)/(a (1 + d s)) u
/// L is the steady-state Kalman gain for process noise Q on u and measurement noise R: the
/// authors' continuous Kalman Filter block with time-invariant A, Q = 0 and R = 2.56e-10 m²,
/// which is then a steady-state filter with L = 0.
/// Continuous states (7): the three lead states, x̂1 (m), x̂2 (m/s), Φ (m/s) and the command
/// filter's w. Logged: x̂1, x̂2, u, Φ, E, x0d; x̂1 is the tracking estimate.
class NsmcController final : public Controller, public BuiltForLoopStep {
 public:
  struct Options {
    LiSlidingOptions law;           ///< the sliding law's constants
    double kalman_q = 0.0;          ///< process noise intensity Q on u, m²/s³ (≥ 0); 0 → L = 0
    double kalman_r_m2 = 2.56e-10;  ///< measurement noise R, m² (> 0)

    bool IsValid(std::string* why) const;
  };

  static const OptionsSchema<Options>& schema();
  /// The registry entry "nsmc".
  static ControllerType type();

  NsmcController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "nsmc"; }
  static constexpr int kNumContinuousStates = 7;
  int num_continuous_states() const override { return kNumContinuousStates; }
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override;
  std::vector<SignalInfo> signal_info() const override;
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override;
  int tracking_estimate_signal() const override { return 0; }

  const Options& options() const { return options_; }
  double built_for_dt_s() const override { return dt_s_; }
  const Eigen::Vector2d& estimator_gain() const { return l_; }

  /// Command y_gc (m) and the state derivatives, for any lane type; every derivative computed
  /// before the first is stored (see SmcController::evaluate_lanes).
  template <class L>
  RTHS_INLINE L evaluate_lanes(const LaneInputs<L>& in, std::span<const L> xc, std::span<L> dxc) const {
    const LiSlidingTerms<L> t = terms(in, xc);
    const double alpha1 = options_.law.c_bar_per_s2, alpha2 = options_.law.b_bar_per_s;
    const L lead_x = law_.lead_rate(in.x_d_m, xc[0]);
    const L lead_v = law_.lead_rate(in.v_d_mps, xc[1]);
    const L lead_a = law_.lead_rate(in.a_d_mps2, xc[2]);
    const L innovation = in.x_m_m - xc[kXhat1];
    const L xhat1 = xc[kXhat2] + l_(0) * innovation;
    const L xhat2 = -alpha1 * xc[kXhat1] - alpha2 * xc[kXhat2] + t.u + l_(1) * innovation;
    const L w = law_.command_filter_rate(t.u, xc[kCommandFilter]);
    const L y_gc = law_.command(t.u, xc[kCommandFilter]);
    dxc[0] = lead_x;
    dxc[1] = lead_v;
    dxc[2] = lead_a;
    dxc[kXhat1] = xhat1;
    dxc[kXhat2] = xhat2;
    dxc[kPhi] = t.phi_rate;
    dxc[kCommandFilter] = w;
    return y_gc;
  }
  template <class L>
  RTHS_INLINE L tracking_estimate_lanes(std::span<const L> xc) const {
    return xc[kXhat1];
  }

 private:
  static constexpr int kXhat1 = 3, kXhat2 = 4, kPhi = 5, kCommandFilter = 6;
  template <class L>
  RTHS_INLINE LiSlidingTerms<L> terms(const LaneInputs<L>& in, std::span<const L> xc) const {
    return law_.law<L>(in.x_d_m, in.v_d_mps, in.a_d_mps2, xc[0], xc[1], xc[2], L(options_.law.c_bar_per_s2),
                       L(options_.law.b_bar_per_s), xc[kXhat1], xc[kXhat2], xc[kPhi]);
  }

  Options options_;
  double dt_s_;
  LiSlidingLaw law_;
  Eigen::Vector2d l_;
};

}  // namespace rths
