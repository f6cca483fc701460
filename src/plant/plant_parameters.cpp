#include "rths/plant/plant_parameters.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace rths {

double PlantParameters::specimen_damping_Ns_per_m() const {
  return 2.0 * specimen_damping_ratio * std::sqrt(specimen_stiffness_N_per_m * specimen_mass_kg);
}

bool PlantParameters::IsValid(std::string* why) const {
  const std::pair<const char*, double> all[] = {
      {"a1_beta0", a1_beta0},
      {"a2_N_per_m", a2_N_per_m},
      {"a3_per_s", a3_per_s},
      {"beta1_per_s", beta1_per_s},
      {"beta2_per_s2", beta2_per_s2},
      {"command_gain", command_gain},
      {"specimen_mass_kg", specimen_mass_kg},
      {"specimen_stiffness_N_per_m", specimen_stiffness_N_per_m},
      {"specimen_damping_ratio", specimen_damping_ratio},
      {"force_limit_N", force_limit_N},
      {"command_delay_ms", command_delay_ms},
  };
  for (const auto& [name, value] : all) {
    if (!std::isfinite(value)) {
      if (why) *why = std::string("plant parameter ") + name + " is not finite";
      return false;
    }
  }
  const std::pair<const char*, double> positive[] = {
      {"specimen_mass_kg", specimen_mass_kg},
      {"specimen_stiffness_N_per_m", specimen_stiffness_N_per_m},
      {"force_limit_N", force_limit_N},
  };
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0)) {
      if (why) *why = std::string("plant parameter ") + name + " = " + std::to_string(value) +
                      ", expected > 0";
      return false;
    }
  }
  if (specimen_damping_ratio < 0.0) {
    if (why) *why = "plant parameter specimen_damping_ratio must be >= 0";
    return false;
  }
  if (!(command_delay_ms >= 0.0 && command_delay_ms <= kMaxCommandDelay_ms)) {
    if (why) *why = "plant parameter command_delay_ms = " + std::to_string(command_delay_ms) + ", expected 0 to " +
                    std::to_string(kMaxCommandDelay_ms) + " ms";
    return false;
  }
  return true;
}

int PlantParameters::command_delay_ticks(double dt_s) const {
  return static_cast<int>(std::floor(command_delay_ms * 1e-3 / dt_s + 0.5));
}

}  // namespace rths
