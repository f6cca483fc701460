// Model-based feedforward plus PI feedback: a third controller from the RTHS literature, as an
// rths plug-in. The feedforward inverts the nominal reduced plant of the SMC paper,
//   G_pr(s) = a/(s² + b s + c) · (1 + d s)/(1 + e s),
// acting on phase-led targets; a PI on the tracking error corrects what the model misses:
//   x* = x_d + τ v_d,  v* = v_d + τ a_d,  a* = a_d            (phase lead by τ)
//   u  = a* + b v* + c x*                                    (inverse of a/(s² + b s + c))
//   y_ff = (1 + e s)/(a (1 + d s)) · u                       (inverse of the lead-lag part)
//   y_gc = y_ff + kp (x* − x_m) + ki ∫ (x* − x_m) dt
// Continuous states: the lead-lag filter's state w (w' = (u − w)/d) and the error integral.
// Logged signals: y_ff (m) and the tracking error x* − x_m (m).
//
// The law is written once, as templates over the lane type (terms_of, evaluate_lanes): the scalar
// Controller methods call it with double, the batched form (BatchedController) with
// rths::BatchLanes, so campaigns run it eight plants at a time with the same results.
#include <rths/plugin.hpp>

namespace {

class FeedforwardPiController final : public rths::Controller, public rths::BatchedController {
 public:
  FeedforwardPiController(const rths::ControllerContext& context, const rths::ControllerParameters& p)
      : a_(p.number("a", 53354.0, rths::ParameterBounds::positive())),
        b_(p.number("b", 221.64, rths::ParameterBounds::non_negative())),
        c_(p.number("c", 54290.0, rths::ParameterBounds::non_negative())),
        d_s_(p.number("d", 1.0595e-4, rths::ParameterBounds::positive())),
        e_s_(p.number("e", 2.1072e-2, rths::ParameterBounds::positive())),
        lead_s_(p.number("lead", context.dt_s, rths::ParameterBounds::non_negative())),
        kp_(p.number("kp", 1.0, rths::ParameterBounds::non_negative())),
        ki_per_s_(p.number("ki", 150.0, rths::ParameterBounds::non_negative())) {}

  std::string name() const override { return "feedforward-pi"; }
  int num_continuous_states() const override { return 2; }

  double evaluate(const rths::ControllerInputs& in, std::span<const double> xc, std::span<const double>,
                  std::span<double> dxc) const override {
    return evaluate_lanes<double>({in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N}, xc, dxc);
  }

  // The batched form: the same law on eight runs at once.
  void evaluate(const rths::LaneInputs<rths::BatchLanes>& in, std::span<const rths::BatchLanes> xc,
                std::span<const rths::BatchLanes>, std::span<rths::BatchLanes> dxc,
                rths::BatchLanes& y_gc_m) const override {
    y_gc_m = evaluate_lanes<rths::BatchLanes>(in, xc, dxc);
  }

  std::vector<rths::SignalInfo> signal_info() const override {
    return {{"y_ff", "m", "model-based feedforward command"}, {"error", "m", "phase-led target minus x_m"}};
  }

  void signals(const rths::ControllerInputs& in, std::span<const double> xc, std::span<const double>,
               std::span<double> out) const override {
    const Terms<double> t = terms_of<double>({in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N}, xc);
    out[0] = t.feedforward_m;
    out[1] = t.error_m;
  }

 private:
  static constexpr int kFilter = 0, kIntegral = 1;
  template <class L>
  struct Terms {
    L u, feedforward_m, error_m;
  };

  template <class L>
  Terms<L> terms_of(const rths::LaneInputs<L>& in, std::span<const L> xc) const {
    const L x = in.x_d_m + lead_s_ * in.v_d_mps;
    const L v = in.v_d_mps + lead_s_ * in.a_d_mps2;
    const L u = in.a_d_mps2 + b_ * v + c_ * x;
    // (1 + e s)/(1 + d s) = e/d + (1 − e/d)/(1 + d s)
    const double ratio = e_s_ / d_s_;
    return {u, (ratio * u + (1.0 - ratio) * xc[kFilter]) / a_, x - in.x_m_m};
  }

  template <class L>
  L evaluate_lanes(const rths::LaneInputs<L>& in, std::span<const L> xc, std::span<L> dxc) const {
    const Terms<L> t = terms_of<L>(in, xc);
    dxc[kFilter] = (t.u - xc[kFilter]) / d_s_;
    dxc[kIntegral] = t.error_m;
    return t.feedforward_m + kp_ * t.error_m + ki_per_s_ * xc[kIntegral];
  }

  double a_, b_, c_, d_s_, e_s_, lead_s_, kp_, ki_per_s_;
};

}  // namespace

RTHS_CONTROLLER_PLUGIN(FeedforwardPiController)
