#include "rths/control/amb_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace rths {

const OptionsSchema<AmbController::Options>& AmbController::schema() {
  static const auto s = [] {
    const auto positive = ParameterBounds::positive();
    OptionsSchema<Options> o("amb");
    o.number("log10_gamma0", &Options::log10_gamma0, {}, "1", "adaptive gain of a0: Gamma_00 = 10^value (1/s)")
        .number("log10_gamma1", &Options::log10_gamma1, {}, "1", "adaptive gain of a1: Gamma_11 = 10^value (s)")
        .number("log10_gamma2", &Options::log10_gamma2, {}, "1", "adaptive gain of a2: Gamma_22 = 10^value (s^2)")
        .number("log10_gamma3", &Options::log10_gamma3, {}, "1", "adaptive gain of a3: Gamma_33 = 10^value (s^3)")
        .flag("adapt", &Options::adapt, "adapt the coefficients; false: the inverse model with theta(0) alone")
        .number("filter_cutoff", &Options::filter_cutoff_Hz, positive, "Hz",
                "cut-off of the 4th-order Butterworth filter B on x_m and on x_c (below half the loop rate)")
        .number("model_gain", &Options::model_gain, positive, "1",
                "command gain of the initial third-order load-system model that gives theta(0)")
        .number("converter_range", [](Options& x) -> double& { return x.converters.range; }, positive, "m",
                "D/A range: the command clips at +-range")
        .number("converter_resolution", [](Options& x) -> double& { return x.converters.resolution; }, positive,
                "m", "D/A quantization step (2^-18 m)");
    return o;
  }();
  return s;
}

bool AmbController::Options::IsValid(std::string* why) const {
  if (!schema().IsValid(*this, why)) return false;
  for (double g : {log10_gamma0, log10_gamma1, log10_gamma2, log10_gamma3}) {
    if (!(std::abs(g) <= 300.0)) {
      if (why) *why = "amb parameter 'log10_gamma*' = " + std::to_string(g) + ", expected within [-300, 300]";
      return false;
    }
  }
  return true;
}

ControllerType AmbController::type() {
  return controller_type<AmbController>(
      "amb", "Adaptive model-based compensation of Galmez and Fermandois: adaptive inverse model (docs/model.md §14)");
}

std::array<double, 4> AmbController::initial_coefficients(const PlantParameters& p, double model_gain) {
  // den(s) = (s² + β1 s + β2)((1 + a2) s + a3) + a1β0, num = g a1β0.
  const double c = 1.0 + p.a2_N_per_m;
  const double num = model_gain * p.a1_beta0;
  return {(p.a3_per_s * p.beta2_per_s2 + p.a1_beta0) / num, (c * p.beta2_per_s2 + p.a3_per_s * p.beta1_per_s) / num,
          (c * p.beta1_per_s + p.a3_per_s) / num, c / num};
}

AmbController::AmbController(const ControllerContext& context, const Options& options)
    : AmbController(context, options, !options.adapt) {}

AmbController::AmbController(const ControllerContext& context, const Options& options, bool frozen)
    : options_(options), context_(context), frozen_(frozen), dt_s_(context.dt_s) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const double f = 1.0 / context.dt_s, f2 = f * f, f3 = f2 * f;
  fir_ = {{{1.0, 0.0, 0.0, 0.0}, {f, -f, 0.0, 0.0}, {f2, -2.0 * f2, f2, 0.0}, {f3, -3.0 * f3, 3.0 * f3, -f3}}};
  gamma_ = {std::pow(10.0, options.log10_gamma0), std::pow(10.0, options.log10_gamma1),
            std::pow(10.0, options.log10_gamma2), std::pow(10.0, options.log10_gamma3)};
  theta0_ = initial_coefficients(context.nominal_plant, options.model_gain);
  try {
    filter_ = butterworth_lowpass4(options.filter_cutoff_Hz, context.dt_s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("amb parameter 'filter_cutoff': " + std::string(e.what()));
  }
  converter_ = Converter(options.converters);
}

std::unique_ptr<Controller> AmbController::idealised() const {
  Options o = options_;
  o.converters = ideal_converters();
  return std::unique_ptr<Controller>(new AmbController(context_, o, true));
}

void AmbController::initialize(std::span<double> xc, std::span<double>) const {
  for (std::size_t i = 0; i < xc.size(); ++i) xc[i] = theta0_[i];
}

void AmbController::update_discrete(const ControllerInputs& in, std::span<const double> xc,
                                    std::span<double> xd) const {
  update_discrete_lanes<double>(to_lane_inputs(in), xc, xd);
}

double AmbController::evaluate(const ControllerInputs&, std::span<const double> xc, std::span<const double> xd,
                               std::span<double> dxc) const {
  return evaluate_lanes<double>(xc, xd, dxc);
}

std::vector<SignalInfo> AmbController::signal_info() const {
  return {{"x_c", "m", "compensated command before the D/A converter"},
          {"a0", "1", "adapted coefficient of x_d"},
          {"a1", "s", "adapted coefficient of the target's velocity"},
          {"a2", "s^2", "adapted coefficient of the target's acceleration"},
          {"a3", "s^3", "adapted coefficient of the target's jerk"},
          {"e", "m", "normalised adaptation error"}};
}

void AmbController::signals(const ControllerInputs&, std::span<const double> xc, std::span<const double> xd,
                            std::span<double> out) const {
  double x_c = 0.0;
  for (int i = 0; i < 4; ++i) x_c += coefficient(xc, i) * xd[kPhiTarget + i];
  out[0] = x_c;
  for (int i = 0; i < 4; ++i) out[1 + i] = coefficient(xc, i);
  out[5] = adaptation_error(xc, xd);
}

}  // namespace rths
