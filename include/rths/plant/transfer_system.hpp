// The transfer system's continuous dynamics: servo valve, actuator with force limit, specimen
// (BENCHMARK.md §2). Stateless: the simulation owns the state vector.
#pragma once

#include <algorithm>
#include <span>

#include "rths/plant/plant_parameters.hpp"

namespace rths {

/// Dynamics, with e = gain·y_gc − x and f_c = clip(f, ±force_limit):
///   q'' = a1β0·e − β1 q' − β2 q          (servo valve Q(s) = a1β0/(s² + β1 s + β2))
///   f'  = −a3 f + q − a2·x'              (actuator 1/(s + a3); a2·x' given by the caller)
///   x'' = (f_c − c_e x' − k_e x)/m_e     (specimen)
/// The actuator state f is not clipped; only the force acting on the specimen is.
/// State (kNumStates = 5): [q, q', f (N), x (m), x' (m/s)].
class TransferSystem {
 public:
  static constexpr int kNumStates = 5;
  static constexpr int kValve = 0;         ///< q, servo-valve output (force rate), N/s
  static constexpr int kValveRate = 1;     ///< q', N/s²
  static constexpr int kForce = 2;         ///< f, actuator force before the limit, N
  static constexpr int kDisplacement = 3;  ///< x, specimen displacement, m
  static constexpr int kVelocity = 4;      ///< x', specimen velocity, m/s

  /// `p` must satisfy PlantParameters::IsValid.
  explicit TransferSystem(const PlantParameters& p)
      : a1b0_(p.a1_beta0), a2_(p.a2_N_per_m), a3_(p.a3_per_s), b1_(p.beta1_per_s),
        b2_(p.beta2_per_s2), gain_(p.command_gain), inv_m_(1.0 / p.specimen_mass_kg),
        c_(p.specimen_damping_Ns_per_m()), k_(p.specimen_stiffness_N_per_m),
        limit_(p.force_limit_N) {}

  /// Force acting on the specimen, N: the actuator force clipped to ±force_limit_N.
  double clipped_force(double f_N) const { return std::clamp(f_N, -limit_, limit_); }
  bool at_force_limit(double f_N) const { return f_N >= limit_ || f_N <= -limit_; }

  /// a2 (N/m), so that callers can form the a2·x' term (exactly or as Simulink does).
  double a2_N_per_m() const { return a2_; }

  /// Writes ds/dt for state s given the command y_gc (m) and the value of the a2·x' term (N/s).
  void derivative(std::span<const double, kNumStates> s, double y_gc_m, double a2_velocity_term,
                  std::span<double, kNumStates> ds) const {
    const double error_m = gain_ * y_gc_m - s[kDisplacement];
    ds[kValve] = s[kValveRate];
    ds[kValveRate] = a1b0_ * error_m - b1_ * s[kValveRate] - b2_ * s[kValve];
    ds[kForce] = -a3_ * s[kForce] + s[kValve] - a2_velocity_term;
    ds[kDisplacement] = s[kVelocity];
    ds[kVelocity] = (clipped_force(s[kForce]) - c_ * s[kVelocity] - k_ * s[kDisplacement]) * inv_m_;
  }

 private:
  double a1b0_, a2_, a3_, b1_, b2_, gain_, inv_m_, c_, k_, limit_;
};

}  // namespace rths
