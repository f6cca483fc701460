#include "rths/control/smc_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <memory>
#include <utility>

#include "rths/control/kalman_gain.hpp"

namespace rths {
namespace {

double sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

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
      "smc", "Sliding mode controller of Li et al. with estimator and boundary layer (BENCHMARK.md 6)");
}

SmcController::SmcController(const ControllerContext& context, const Options& options)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  tau_s_ = options.lead_tau_s > 0.0 ? options.lead_tau_s : context.dt_s;
  b_tilde_ = options.b_uncertainty * options.b_bar_per_s;
  c_tilde_ = options.c_uncertainty * options.c_bar_per_s2;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -options.c_bar_per_s2, -options.b_bar_per_s;
  l_ = steady_state_kalman_gain(a, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0),
                                options.kalman_q, options.kalman_r_m2)
           .gain;
}

SmcController::LawTerms SmcController::law(const ControllerInputs& in,
                                           std::span<const double> xc) const {
  const auto& o = options_;
  LawTerms t;
  // G_pl(s) = (1 + 2τs)/(1 + τs) = 2 − 1/(1 + τs): output 2·input − low-pass state.
  t.x1d = 2.0 * in.x_d_m - xc[kLeadX];
  t.x2d = 2.0 * in.v_d_mps - xc[kLeadV];
  t.dx2d = 2.0 * in.a_d_mps2 - xc[kLeadA];
  const double x1 = xc[kXhat1];
  const double x2 = xc[kXhat2];
  const double phi = xc[kPhi];
  const double u_bar = o.b_bar_per_s * x2 + o.c_bar_per_s2 * x1 + t.dx2d - o.lambda_per_s * (x2 - t.x2d);
  const double k = b_tilde_ * std::abs(x2) + c_tilde_ * std::abs(x1) + o.eta;
  t.e = x2 - t.x2d + o.lambda_per_s * (x1 - t.x1d);
  double sat = sign(t.e);
  double k_bar = k;
  t.phi_rate = 0.0;
  if (o.boundary_layer) {
    t.phi_rate = b_tilde_ * std::abs(t.x2d) + c_tilde_ * std::abs(t.x1d) + o.eta - o.lambda_per_s * phi;
    k_bar = k - t.phi_rate;
    if (std::abs(t.e) < phi) sat = t.e / phi;
  }
  t.u = u_bar - k_bar * sat;
  return t;
}

double SmcController::evaluate(const ControllerInputs& in, std::span<const double> xc,
                               std::span<const double>, std::span<double> dxc) const {
  const auto& o = options_;
  const LawTerms t = law(in, xc);
  dxc[kLeadX] = (in.x_d_m - xc[kLeadX]) / tau_s_;
  dxc[kLeadV] = (in.v_d_mps - xc[kLeadV]) / tau_s_;
  dxc[kLeadA] = (in.a_d_mps2 - xc[kLeadA]) / tau_s_;
  const double innovation = in.x_m_m - xc[kXhat1];
  dxc[kXhat1] = xc[kXhat2] + l_(0) * innovation;
  dxc[kXhat2] = -o.c_bar_per_s2 * xc[kXhat1] - o.b_bar_per_s * xc[kXhat2] + t.u + l_(1) * innovation;
  dxc[kPhi] = t.phi_rate;
  // (1 + e s)/(a (1 + d s)) = (1/a)[(e/d) + (1 − e/d)/(1 + d s)].
  dxc[kCommandFilter] = (t.u - xc[kCommandFilter]) / o.d_s;
  const double ratio = o.e_s / o.d_s;
  return (ratio * t.u + (1.0 - ratio) * xc[kCommandFilter]) / o.a;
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
