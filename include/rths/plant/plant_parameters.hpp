// Parameters of the transfer system (servo valve, actuator, specimen), docs/model.md §2.
#pragma once

#include <string>

namespace rths {

/// The control plant: y_gc (command, m) → servo valve → actuator force f (N) → specimen x (m).
/// Defaults are the benchmark's nominal values. The four uncertain parameters of the benchmark
/// are a3_per_s, beta1_per_s, beta2_per_s2 and specimen_stiffness_N_per_m.
struct PlantParameters {
  /// The largest command delay a plant may have, ms (a delay of 1 s is 4096 ticks at 4096 Hz).
  static constexpr double kMaxCommandDelay_ms = 1000.0;

  /// Servo-valve gain a1·β0 of Q(s) = a1β0/(s² + β1 s + β2), (N/s)/m·s² (force rate per m of error).
  double a1_beta0 = 2.1283e13;
  /// Actuator velocity feedback a2 (force rate per specimen velocity), N/m.
  double a2_N_per_m = 4.2297e6;
  /// Actuator pole a3 of 1/(s + a3), s⁻¹. Uncertain: N(3.3, 1.3).
  double a3_per_s = 3.3;
  /// Servo-valve damping term β1, s⁻¹. Uncertain: N(425, 3.3).
  double beta1_per_s = 425.0;
  /// Servo-valve stiffness term β2, s⁻². Uncertain: N(9.9976e4, 3.3e3).
  double beta2_per_s2 = 9.9976e4;
  /// Gain applied to the command y_gc before the servo valve, dimensionless. The SMC paper's
  /// own model uses 1.0.
  double command_gain = 1.0261;
  /// Specimen mass m_e, kg.
  double specimen_mass_kg = 29.13;
  /// Specimen stiffness k_e, N/m. Uncertain: N(1.19e6, 5e4).
  double specimen_stiffness_N_per_m = 1.19e6;
  /// Specimen damping ratio ζ_e, dimensionless; c_e = 2 ζ_e √(k_e m_e).
  double specimen_damping_ratio = 0.0097;
  /// Actuator force limit: the force on the specimen is clipped to ±force_limit_N, N (> 0).
  double force_limit_N = 8900.0;
  /// Pure delay added to the command between the controller and the D/A converter (the plant
  /// sees the command of command_delay_ticks(dt) ticks earlier), ms (>= 0). Rounded to whole
  /// loop ticks (docs/model.md §4). 0 in the benchmark.
  double command_delay_ms = 0.0;

  /// command_delay_ms in whole ticks of the loop step dt_s: round(command_delay_ms / 1000 / dt_s),
  /// halves up.
  int command_delay_ticks(double dt_s) const;

  /// c_e = 2 ζ_e √(k_e m_e), N·s/m, recomputed from the (sampled) k_e.
  double specimen_damping_Ns_per_m() const;

  /// True when every value is finite, masses, stiffnesses and the force limit are positive, and
  /// the command delay is >= 0 and at most kMaxCommandDelay_ms.
  /// a3 may be negative (the benchmark's N(3.3, 1.3) does not truncate). On false, `why`
  /// (if given) names the offending field and its value.
  bool IsValid(std::string* why) const;
};

}  // namespace rths
