#include "rths/plant/plant_parameter_schema.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace rths {

const std::vector<PlantParameterInfo>& plant_parameter_schema() {
  static const std::vector<PlantParameterInfo> schema = [] {
    std::vector<PlantParameterInfo> s;
    // The benchmark's four, in the order every results file has them.
    s.push_back({"a3", "a3", "$a_3$", "1/s", 3.3, 1.3, false, "actuator pole",
                 "actuator 1/(s + a3): f' = -a3 f + q - a2 x'", "a3_per_s", &PlantParameters::a3_per_s});
    s.push_back({"beta1", "β1", "$\\beta_1$", "1/s", 425.0, 3.3, false, "servo-valve damping term",
                 "servo valve a1β0/(s² + β1 s + β2)", "beta1_per_s", &PlantParameters::beta1_per_s});
    s.push_back({"beta2", "β2", "$\\beta_2$", "1/s^2", 9.9976e4, 3.3e3, false, "servo-valve stiffness term",
                 "servo valve a1β0/(s² + β1 s + β2)", "beta2_per_s2", &PlantParameters::beta2_per_s2});
    s.push_back({"ke", "k_e", "$k_e$", "N/m", 1.19e6, 5e4, true, "specimen stiffness",
                 "specimen m_e x'' + c_e x' + k_e x = f_c, c_e from ζ_e; numerical substructure K_N = K - K_E",
                 "ke_N_per_m", &PlantParameters::specimen_stiffness_N_per_m});
    // Optional: fixed at their nominal values unless a study gives them a distribution.
    s.push_back({"me", "m_e", "$m_e$", "kg", 29.13, 0.0, true, "specimen mass",
                 "specimen m_e x'' + c_e x' + k_e x = f_c; numerical substructure M_N = M - M_E", "me_kg",
                 &PlantParameters::specimen_mass_kg});
    s.push_back({"zeta_e", "ζ_e", "$\\zeta_e$", "1", 0.0097, 0.0, false,
                 "specimen damping ratio (c_e = 2 ζ_e √(k_e m_e), so c_e follows the sampled k_e and m_e)",
                 "specimen damping c_e; numerical substructure C_N = C - C_E", "zeta_e",
                 &PlantParameters::specimen_damping_ratio});
    s.push_back({"a2", "a2", "$a_2$", "N/m", 4.2297e6, 0.0, false, "actuator velocity feedback",
                 "actuator f' = -a3 f + q - a2 x'", "a2_N_per_m", &PlantParameters::a2_N_per_m});
    s.push_back({"a1beta0", "a1β0", "$a_1\\beta_0$", "N/(s^2 m)", 2.1283e13, 0.0, false, "servo-valve gain",
                 "servo valve a1β0/(s² + β1 s + β2) on g y_gc - x", "a1beta0", &PlantParameters::a1_beta0});
    s.push_back({"command_delay_ms", "τ_c", "$\\tau_c$", "ms", 0.0, 0.0, false,
                 "pure delay added to the command, rounded to whole loop ticks (0 to 1000 ms)",
                 "the plant sees the controller's command of round(τ_c/dt) ticks earlier",
                 "command_delay_ms", &PlantParameters::command_delay_ms, true});
    return s;
  }();
  return schema;
}

const PlantParameterInfo* find_plant_parameter(std::string_view name) {
  for (const auto& p : plant_parameter_schema()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string plant_parameter_names() {
  std::string out;
  for (const auto& p : plant_parameter_schema()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

bool PlantParameterInfo::IsValidValue(double value, std::string* why) const {
  const bool below = non_negative && !(value >= 0.0 && value <= PlantParameters::kMaxCommandDelay_ms);
  if (!std::isfinite(value) || (positive && !(value > 0.0)) || below) {
    if (why) {
      *why = fmt::format("plant parameter '{}' = {}: expected a finite number{} ({})", name, value,
                         positive ? " > 0" : (non_negative ? " from 0 to 1000" : ""), unit);
    }
    return false;
  }
  return true;
}

namespace {

std::string distribution_text(const PlantParameterInfo& p) {
  return p.in_benchmark() ? fmt::format("normal({:.6g}, {:.6g})", p.nominal, p.benchmark_std)
                          : fmt::format("fixed at {:.6g}", p.nominal);
}

}  // namespace

std::string plant_parameters_markdown() {
  std::string out = "| name | symbol | unit | nominal | benchmark distribution | what | enters |\n"
                    "|---|---|---|---|---|---|---|\n";
  for (const auto& p : plant_parameter_schema()) {
    out += fmt::format("| `{}` | {} | {} | {:.6g} | {} | {} | {} |\n", p.name, p.symbol, p.unit, p.nominal,
                       distribution_text(p), p.description, p.enters);
  }
  return out;
}

std::string plant_parameters_text() {
  std::string out;
  for (const auto& p : plant_parameter_schema()) {
    out += fmt::format("{:<8} {:<5} {:<10} nominal {:<10.6g} {:<26} {}\n", p.name, p.symbol, p.unit, p.nominal,
                       distribution_text(p), p.description);
  }
  return out;
}

std::string plant_parameters_json() {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& p : plant_parameter_schema()) {
    out.push_back({{"name", p.name}, {"symbol", p.symbol}, {"latex", p.latex}, {"unit", p.unit},
                   {"nominal", p.nominal}, {"benchmark_std", p.benchmark_std}, {"in_benchmark", p.in_benchmark()},
                   {"positive", p.positive}, {"description", p.description}, {"enters", p.enters}});
  }
  return out.dump(2) + "\n";
}

}  // namespace rths
