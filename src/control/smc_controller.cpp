#include "rths/control/smc_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "rths/control/kalman_gain.hpp"

namespace rths {
namespace {

double sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

bool SmcController::Options::IsValid(std::string* why) const {
  const std::pair<const char*, double> finite[] = {
      {"a", a}, {"b_bar", b_bar_per_s}, {"c_bar", c_bar_per_s2}, {"d", d_s}, {"e", e_s},
      {"b_uncertainty", b_uncertainty}, {"c_uncertainty", c_uncertainty},
      {"lambda", lambda_per_s}, {"eta", eta}, {"kalman_q", kalman_q}, {"kalman_r", kalman_r_m2},
      {"lead_tau", lead_tau_s}};
  for (const auto& [name, value] : finite) {
    if (!std::isfinite(value)) {
      if (why) *why = std::string("smc option ") + name + " is not finite";
      return false;
    }
  }
  const std::pair<const char*, double> positive[] = {
      {"a", a}, {"d", d_s}, {"e", e_s}, {"lambda", lambda_per_s}, {"kalman_r", kalman_r_m2}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0)) {
      if (why) *why = std::string("smc option ") + name + " = " + std::to_string(value) + ", expected > 0";
      return false;
    }
  }
  const std::pair<const char*, double> non_negative[] = {
      {"b_uncertainty", b_uncertainty}, {"c_uncertainty", c_uncertainty}, {"eta", eta},
      {"kalman_q", kalman_q}, {"lead_tau", lead_tau_s}, {"b_bar", b_bar_per_s},
      {"c_bar", c_bar_per_s2}};
  for (const auto& [name, value] : non_negative) {
    if (!(value >= 0.0)) {
      if (why) *why = std::string("smc option ") + name + " = " + std::to_string(value) + ", expected >= 0";
      return false;
    }
  }
  return true;
}

SmcController::Options SmcController::options_from(const ControllerParameters& p) {
  const auto positive = ParameterBounds::positive();
  const auto non_negative = ParameterBounds::non_negative();
  Options o;
  o.a = p.number("a", o.a, positive);
  o.b_bar_per_s = p.number("b_bar", o.b_bar_per_s, non_negative);
  o.c_bar_per_s2 = p.number("c_bar", o.c_bar_per_s2, non_negative);
  o.d_s = p.number("d", o.d_s, positive);
  o.e_s = p.number("e", o.e_s, positive);
  o.b_uncertainty = p.number("b_uncertainty", o.b_uncertainty, non_negative);
  o.c_uncertainty = p.number("c_uncertainty", o.c_uncertainty, non_negative);
  o.lambda_per_s = p.number("lambda", o.lambda_per_s, positive);
  o.eta = p.number("eta", o.eta, non_negative);
  o.boundary_layer = p.flag("boundary_layer", o.boundary_layer);
  o.kalman_q = p.number("kalman_q", o.kalman_q, non_negative);
  o.kalman_r_m2 = p.number("kalman_r", o.kalman_r_m2, positive);
  o.lead_tau_s = p.number("lead_tau", o.lead_tau_s, non_negative);
  return o;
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
