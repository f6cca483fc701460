#include "rths/control/pi_p_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace rths {

bool PiPController::Options::IsValid(std::string* why) const {
  const std::pair<const char*, double> finite[] = {
      {"kp", kp}, {"ki_per_s", ki_per_s}, {"lead_b1_s", lead_b1_s}, {"lead_b0", lead_b0},
      {"lead_a0_per_s", lead_a0_per_s}, {"converters.range", converters.range},
      {"converters.resolution", converters.resolution}};
  for (const auto& [name, value] : finite) {
    if (!std::isfinite(value)) {
      if (why) *why = std::string("pi-p option ") + name + " is not finite";
      return false;
    }
  }
  const std::pair<const char*, double> positive[] = {{"lead_a0_per_s", lead_a0_per_s},
                                                     {"converters.range", converters.range},
                                                     {"converters.resolution", converters.resolution}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0)) {
      if (why) *why = std::string("pi-p option ") + name + " = " + std::to_string(value) +
                      ", expected > 0";
      return false;
    }
  }
  return true;
}

PiPController::Options PiPController::options_from(const ControllerParameters& p) {
  Options o;
  o.kp = p.number("kp", o.kp);
  o.ki_per_s = p.number("ki", o.ki_per_s);
  o.lead_b1_s = p.number("lead_b1", o.lead_b1_s);
  o.lead_b0 = p.number("lead_b0", o.lead_b0);
  o.lead_a0_per_s = p.number("lead_a0", o.lead_a0_per_s, ParameterBounds::positive());
  o.converters.range = p.number("converter_range", o.converters.range, ParameterBounds::positive());
  o.converters.resolution =
      p.number("converter_resolution", o.converters.resolution, ParameterBounds::positive());
  return o;
}

PiPController::PiPController(const ControllerContext& context, const Options& options)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  lead_ = TustinFilter(options.lead_b1_s, options.lead_b0, 1.0, options.lead_a0_per_s, context.dt_s);
  pi_ = TustinFilter(options.kp, options.ki_per_s, 1.0, 0.0, context.dt_s);
}

void PiPController::update_discrete(const ControllerInputs& in, std::span<const double>,
                                    std::span<double> xd) const {
  const auto& conv = options_.converters;
  const double y_p = digital_to_analog(lead_.step(analog_to_digital(in.x_d_m, conv), xd[kLeadState]), conv);
  const double error = analog_to_digital(y_p - in.x_m_m, conv);
  xd[kCompensatedTarget] = y_p;
  xd[kCommand] = digital_to_analog(pi_.step(error, xd[kPiState]), conv);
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

}  // namespace rths
