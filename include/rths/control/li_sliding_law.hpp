// The sliding-mode law that Li et al.'s NSMC and ASMC share (chart "Controller/Control law" of
// their models vRTHS_NSMC.slx and vRTHS_ASMC.slx, lihongweiseu/ASMC; docs/model.md §15), with the
// parts around it: the phase lead on the targets and the command filter of the reduced plant.
// NSMC runs it with the nominal model α = [c̄, b̄]; ASMC with the estimate α̂.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"

#include "rths/control/parameter_schema.hpp"
#include "rths/numerics/exact_divisor.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// The law's constants (Li et al.'s F2_controller.m), shared by `nsmc` and `asmc`.
struct LiSlidingOptions {
  double a = 53354.0;             ///< reduced-plant gain d1, s⁻² (command filter 1/d1)
  double d_s = 1.0595e-4;         ///< zero time constant d2 of the reduced plant, s (> 0)
  double e_s = 2.1072e-2;         ///< pole time constant d3, s (> 0)
  double c_bar_per_s2 = 54290.0;  ///< α1 of the nominal model x'' + α2 x' + α1 x = u, s⁻²
  double b_bar_per_s = 221.64;    ///< α2 of the nominal model, s⁻¹
  double c_uncertainty = 0.1;     ///< ᾱ1 = c_uncertainty · α1, dimensionless (≥ 0)
  double b_uncertainty = 0.36;    ///< ᾱ2 = b_uncertainty · α2, dimensionless (≥ 0)
  double lambda_per_s = 188.0;    ///< sliding-surface slope λ, s⁻¹ (> 0)
  double lambda1_per_s = 188.0;   ///< boundary-layer rate λ1, s⁻¹ (> 0; the authors set λ1 = λ)
  double eta = 0.1;               ///< reaching gain η, m/s² (≥ 0)
  bool boundary_layer = true;     ///< the authors' sw: false gives k = ᾱ·|x̂| + η, Φ' = 0
  double lead_tau_s = 0.0;        ///< τ of G_pl = (1 + 2τs)/(1 + τs), s; 0 means the loop's dt
};

/// Declares the law's study keys (a, d, e, c_bar, b_bar, c_uncertainty, b_uncertainty, lambda,
/// lambda1, eta, boundary_layer, lead_tau) on `o`, for Options holding a LiSlidingOptions `law`.
template <class Options>
void declare_li_sliding_keys(OptionsSchema<Options>& o) {
  const auto positive = ParameterBounds::positive();
  const auto non_negative = ParameterBounds::non_negative();
  o.number("a", [](Options& x) -> double& { return x.law.a; }, positive, "1/s^2",
           "reduced plant a (1 + d s)/((1 + e s)(s^2 + alpha2 s + alpha1)): a (the authors' d1)")
      .number("d", [](Options& x) -> double& { return x.law.d_s; }, positive, "s", "reduced plant: zero time constant d (d2)")
      .number("e", [](Options& x) -> double& { return x.law.e_s; }, positive, "s", "reduced plant: pole time constant e (d3)")
      .number("c_bar", [](Options& x) -> double& { return x.law.c_bar_per_s2; }, non_negative, "1/s^2",
              "nominal model: alpha1")
      .number("b_bar", [](Options& x) -> double& { return x.law.b_bar_per_s; }, non_negative, "1/s",
              "nominal model: alpha2")
      .number("c_uncertainty", [](Options& x) -> double& { return x.law.c_uncertainty; }, non_negative, "1",
              "bound on |alpha1 error| / alpha1")
      .number("b_uncertainty", [](Options& x) -> double& { return x.law.b_uncertainty; }, non_negative, "1",
              "bound on |alpha2 error| / alpha2")
      .number("lambda", [](Options& x) -> double& { return x.law.lambda_per_s; }, positive, "1/s",
              "sliding-surface slope lambda")
      .number("lambda1", [](Options& x) -> double& { return x.law.lambda1_per_s; }, positive, "1/s",
              "boundary-layer rate lambda1")
      .number("eta", [](Options& x) -> double& { return x.law.eta; }, non_negative, "m/s^2", "reaching gain eta")
      .flag("boundary_layer", [](Options& x) -> bool& { return x.law.boundary_layer; },
            "boundary layer Phi' = eta + alpha_bar |x_hat| - lambda1 Phi; false: sat = sign(E)")
      .number("lead_tau", [](Options& x) -> double& { return x.law.lead_tau_s; }, non_negative, "s",
              "time constant of the target lead G_pl = (1 + 2 tau s)/(1 + tau s); 0: the loop step");
}

/// The law at one evaluation, for any lane type.
template <class L>
struct LiSlidingTerms {
  L x0d, x1d, x2d;  ///< lead-compensated targets (m, m/s, m/s²)
  L u;              ///< command to the reduced plant, m/s²
  L phi_rate;       ///< Φ', m/s²
  L e;              ///< sliding variable E, m/s
};

/// The signals NSMC and ASMC both log, in this order: x_hat1, x_hat2, u, phi, e, x0d.
inline std::vector<SignalInfo> li_sliding_signal_info() {
  return {{"x_hat1", "m", "estimated specimen displacement"},
          {"x_hat2", "m/s", "estimated specimen velocity"},
          {"u", "m/s^2", "command to the reduced plant"},
          {"phi", "m/s", "boundary-layer width"},
          {"e", "m/s", "sliding variable E"},
          {"x0d", "m", "phase-lead compensated target"}};
}
/// Their values: the estimates x̂1, x̂2, the width Φ and the law's terms.
inline void li_sliding_signals(double x_hat1, double x_hat2, double phi, const LiSlidingTerms<double>& t,
                               std::span<double> out) {
  out[0] = x_hat1;
  out[1] = x_hat2;
  out[2] = t.u;
  out[3] = phi;
  out[4] = t.e;
  out[5] = t.x0d;
}

/// The law and its surroundings, ready to run: lead filters on the targets (three states),
/// the sliding law, the command filter y_gc = (1 + e s)/(a (1 + d s)) u (one state w).
class LiSlidingLaw {
 public:
  LiSlidingLaw() = default;
  LiSlidingLaw(const LiSlidingOptions& o, double dt_s)
      : o_(o),
        tau_s_(o.lead_tau_s > 0.0 ? o.lead_tau_s : dt_s),
        c_tilde_(o.c_uncertainty * o.c_bar_per_s2),
        b_tilde_(o.b_uncertainty * o.b_bar_per_s),
        inv_d_per_s_(1.0 / o.d_s),
        u_gain_(o.e_s / o.d_s / o.a),
        filter_gain_((1.0 - o.e_s / o.d_s) / o.a) {}

  const LiSlidingOptions& options() const { return o_; }

  /// u with the model α = [alpha1, alpha2], estimates x0 = x̂ (m), x1 = x̂' (m/s), width Φ (m/s)
  /// and the lead states lead_x, lead_v, lead_a applied to the targets (G_pl = 2 − 1/(1 + τs)).
  template <class L>
  RTHS_INLINE LiSlidingTerms<L> law(const L& x_d, const L& v_d, const L& a_d, const L& lead_x, const L& lead_v,
                                    const L& lead_a, const L& alpha1, const L& alpha2, const L& x0, const L& x1,
                                    const L& phi) const {
    LiSlidingTerms<L> t;
    t.x0d = 2.0 * x_d - lead_x;
    t.x1d = 2.0 * v_d - lead_v;
    t.x2d = 2.0 * a_d - lead_a;
    const L e0 = x0 - t.x0d;
    const L e1 = x1 - t.x1d;
    t.e = e1 + o_.lambda_per_s * e0;
    const L h = t.x2d - o_.lambda_per_s * e1;
    const L u_hat = alpha1 * x0 + alpha2 * x1 + h;
    const L k0 = c_tilde_ * abs_of(x0) + b_tilde_ * abs_of(x1);
    L k;
    if (o_.boundary_layer) {
      k = o_.lambda1_per_s * phi;
      t.phi_rate = o_.eta + k0 - k;
    } else {
      k = k0 + o_.eta;
      t.phi_rate = L(0.0);
    }
    const L sat = select(abs_of(t.e) >= phi, sign_of(t.e), t.e / phi);
    t.u = u_hat - k * sat;
    return t;
  }

  /// The lead states' derivatives: (input − state)/τ.
  template <class L>
  RTHS_INLINE L lead_rate(const L& input, const L& state) const {
    return tau_s_.divide(input - state);
  }
  /// y_gc = (e/(d a)) u + ((1 − e/d)/a) w, m.
  template <class L>
  RTHS_INLINE L command(const L& u, const L& w) const {
    return u_gain_ * u + filter_gain_ * w;
  }
  /// w' = (u − w)/d.
  template <class L>
  RTHS_INLINE L command_filter_rate(const L& u, const L& w) const {
    return (u - w) * inv_d_per_s_;
  }

 private:
  LiSlidingOptions o_;
  ExactDivisor tau_s_{1.0};
  double c_tilde_ = 0.0, b_tilde_ = 0.0;
  double inv_d_per_s_ = 0.0, u_gain_ = 0.0, filter_gain_ = 0.0;
};

}  // namespace rths
