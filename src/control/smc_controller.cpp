#include "rths/control/smc_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <memory>
#include <utility>

#include "rths/control/kalman_gain.hpp"

namespace rths {
const OptionsSchema<SmcController::Options>& SmcController::schema() {
  static const auto s = [] {
    const auto positive = ParameterBounds::positive();
    const auto non_negative = ParameterBounds::non_negative();
    OptionsSchema<Options> o("smc");
    o.number("a", &Options::a, positive, "1/s^2", "reduced plant G_pr = a/(s^2 + b s + c) (1 + d s)/(1 + e s): a")
        .number("b_bar", &Options::b_bar_per_s, non_negative, "1/s", "reduced plant: nominal b")
        .number("c_bar", &Options::c_bar_per_s2, non_negative, "1/s^2", "reduced plant: nominal c")
        .number("d", &Options::d_s, positive, "s", "reduced plant: zero time constant d")
        .number("e", &Options::e_s, positive, "s", "reduced plant: pole time constant e")
        .number("b_uncertainty", &Options::b_uncertainty, non_negative, "1", "bound on |b - b_bar| / b_bar")
        .number("c_uncertainty", &Options::c_uncertainty, non_negative, "1", "bound on |c - c_bar| / c_bar")
        .number("lambda", &Options::lambda_per_s, positive, "1/s", "sliding-surface slope lambda")
        .number("eta", &Options::eta, non_negative, "m/s^2", "reaching gain eta")
        .flag("boundary_layer", &Options::boundary_layer, "adaptive boundary layer Phi; false: sat = sign(E)")
        .number("kalman_q", &Options::kalman_q, non_negative, "m^2/s^3",
                "estimator process noise Q on u (0: L = 0, open-loop estimator as in the paper)")
        .number("kalman_r", &Options::kalman_r_m2, positive, "m^2", "estimator measurement noise R")
        .number("lead_tau", &Options::lead_tau_s, non_negative, "s",
                "time constant of the target lead G_pl = (1 + 2 tau s)/(1 + tau s); 0: the loop step");
    return o;
  }();
  return s;
}

bool SmcController::Options::IsValid(std::string* why) const { return schema().IsValid(*this, why); }

ControllerType SmcController::type() {
  return controller_type<SmcController>(
      "smc", "Sliding mode controller of Li et al. with estimator and boundary layer (docs/model.md §6)");
}

SmcController::SmcController(const ControllerContext& context, const Options& options)
    : options_(options), dt_s_(context.dt_s), tau_s_(options.lead_tau_s > 0.0 ? options.lead_tau_s : context.dt_s) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  b_tilde_ = options.b_uncertainty * options.b_bar_per_s;
  c_tilde_ = options.c_uncertainty * options.c_bar_per_s2;
  const double ratio = options.e_s / options.d_s;  // e/d
  inv_d_per_s_ = 1.0 / options.d_s;
  u_gain_ = ratio / options.a;
  filter_gain_ = (1.0 - ratio) / options.a;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -options.c_bar_per_s2, -options.b_bar_per_s;
  l_ = steady_state_kalman_gain(a, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0),
                                options.kalman_q, options.kalman_r_m2)
           .gain;
}

SmcController::LawTerms SmcController::law(const ControllerInputs& in, std::span<const double> xc) const {
  return law_lanes<double>({in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N}, xc);
}

double SmcController::evaluate(const ControllerInputs& in, std::span<const double> xc,
                               std::span<const double>, std::span<double> dxc) const {
  return evaluate_lanes<double>({in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N}, xc, dxc);
}

std::vector<SignalInfo> SmcController::signal_info() const {
  return {{"x_hat1", "m", "estimated specimen displacement"},
          {"x_hat2", "m/s", "estimated specimen velocity"},
          {"u", "m/s^2", "adjusted command to the reduced plant"},
          {"phi", "m/s", "boundary-layer width"},
          {"e", "m/s", "compact tracking error E"},
          {"x1d", "m", "phase-lead compensated target"}};
}

void SmcController::signals(const ControllerInputs& in, std::span<const double> xc,
                            std::span<const double>, std::span<double> out) const {
  const LawTerms t = law(in, xc);
  out[0] = xc[kXhat1];
  out[1] = xc[kXhat2];
  out[2] = t.u;
  out[3] = xc[kPhi];
  out[4] = t.e;
  out[5] = t.x1d;
}

}  // namespace rths
