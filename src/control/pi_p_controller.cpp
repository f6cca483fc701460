#include "rths/control/pi_p_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <memory>
#include <utility>

namespace rths {

const OptionsSchema<PiPController::Options>& PiPController::schema() {
  static const auto s = [] {
    const auto positive = ParameterBounds::positive();
    OptionsSchema<Options> o("pi-p");
    o.number("kp", &Options::kp, {}, "1", "proportional gain Kp of the PI tracking controller")
        .number("ki", &Options::ki_per_s, {}, "1/s", "integral gain Ki of the PI tracking controller")
        .number("lead_b1", &Options::lead_b1_s, {}, "s", "phase lead G_T = (b1 s + b0)/(s + a0): b1")
        .number("lead_b0", &Options::lead_b0, {}, "1/s", "phase lead G_T: b0")
        .number("lead_a0", &Options::lead_a0_per_s, positive, "1/s", "phase lead G_T: pole a0")
        .number("converter_range", [](Options& x) -> double& { return x.converters.range; }, positive, "m",
                "A/D and D/A range: signals clip at +-range")
        .number("converter_resolution", [](Options& x) -> double& { return x.converters.resolution; }, positive,
                "m", "A/D and D/A quantization step (2^-18 m)");
    return o;
  }();
  return s;
}

bool PiPController::Options::IsValid(std::string* why) const { return schema().IsValid(*this, why); }

ControllerType PiPController::type() {
  return controller_type<PiPController>(
      "pi-p", "The benchmark's PI-P: discrete phase lead on the target and PI tracking (docs/model.md §5)");
}

PiPController::PiPController(const ControllerContext& context, const Options& options)
    : options_(options), dt_s_(context.dt_s) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  converter_ = Converter(options.converters);
  lead_ = TustinFilter(options.lead_b1_s, options.lead_b0, 1.0, options.lead_a0_per_s, context.dt_s);
  pi_ = TustinFilter(options.kp, options.ki_per_s, 1.0, 0.0, context.dt_s);
}

void PiPController::update_discrete(const ControllerInputs& in, std::span<const double>,
                                    std::span<double> xd) const {
  const LaneInputs<double> lanes{in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
  update_discrete_lanes<double>(lanes, xd);
}

double PiPController::evaluate(const ControllerInputs&, std::span<const double>,
                               std::span<const double> xd, std::span<double>) const {
  return xd[kCommand];
}

std::vector<SignalInfo> PiPController::signal_info() const {
  return {{"y_p", "m", "phase-lead compensated target DA(G_T(AD(x_d)))"}};
}

void PiPController::signals(const ControllerInputs&, std::span<const double>,
                            std::span<const double> xd, std::span<double> out) const {
  out[0] = xd[kCompensatedTarget];
}

std::unique_ptr<Controller> PiPController::idealised() const {
  Options ideal = options_;
  ideal.converters = ideal_converters();
  return std::make_unique<PiPController>(ControllerContext{.dt_s = dt_s_}, ideal);
}

}  // namespace rths
