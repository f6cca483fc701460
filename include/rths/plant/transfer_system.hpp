// The transfer system's continuous dynamics: servo valve, actuator with force limit, specimen
// (docs/model.md §2). Stateless: the simulation owns the state vector.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "rths/plant/plant_parameters.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Dynamics, with e = gain·y_gc − x and f_c = clip(f, ±force_limit):
///   q'' = a1β0·e − β1 q' − β2 q          (servo valve Q(s) = a1β0/(s² + β1 s + β2))
///   f'  = −a3 f + q − a2·x'              (actuator 1/(s + a3); a2·x' given by the caller)
///   x'' = (f_c − c_e x' − k_e x)/m_e     (specimen)
/// The actuator state f is not clipped; only the force acting on the specimen is.
/// State (kNumStates = 5): [q, q', f (N), x (m), x' (m/s)].
///
/// Generic over the lane type L (rths/numerics/lanes.hpp): one plant (double) or one plant per
/// lane of a batch, each lane computing what the plant alone computes.
template <class L>
class BasicTransferSystem {
 public:
  static constexpr int kNumStates = 5;
  static constexpr int kValve = 0;         ///< q, servo-valve output (force rate), N/s
  static constexpr int kValveRate = 1;     ///< q', N/s²
  static constexpr int kForce = 2;         ///< f, actuator force before the limit, N
  static constexpr int kDisplacement = 3;  ///< x, specimen displacement, m
  static constexpr int kVelocity = 4;      ///< x', specimen velocity, m/s

  /// Lane i gets plants[i]; each must satisfy PlantParameters::IsValid.
  explicit BasicTransferSystem(std::span<const PlantParameters> plants) {
    for (std::size_t i = 0; i < LaneCount<L>::value; ++i) {
      const PlantParameters& p = plants[i < plants.size() ? i : 0];
      set_lane(a1b0_, i, p.a1_beta0);
      set_lane(a2_, i, p.a2_N_per_m);
      set_lane(a3_, i, p.a3_per_s);
      set_lane(b1_, i, p.beta1_per_s);
      set_lane(b2_, i, p.beta2_per_s2);
      set_lane(gain_, i, p.command_gain);
      set_lane(inv_m_, i, 1.0 / p.specimen_mass_kg);
      set_lane(c_, i, p.specimen_damping_Ns_per_m());
      set_lane(k_, i, p.specimen_stiffness_N_per_m);
      set_lane(limit_, i, p.force_limit_N);
      set_lane(minus_limit_, i, -p.force_limit_N);
    }
  }
  explicit BasicTransferSystem(const PlantParameters& p) : BasicTransferSystem(std::span<const PlantParameters>(&p, 1)) {}

  /// Force acting on the specimen, N: the actuator force clipped to ±force_limit_N.
  RTHS_INLINE L clipped_force(const L& f_N) const { return clamp_between(f_N, minus_limit_, limit_); }
  RTHS_INLINE auto at_force_limit(const L& f_N) const { return f_N >= limit_ || f_N <= minus_limit_; }
  /// F_limit (N), per lane.
  const L& force_limit_N() const { return limit_; }
  /// a2 (N/m), so that callers can form the a2·x' term (exactly or as Simulink does).
  const L& a2_N_per_m() const { return a2_; }

  /// Writes ds/dt for state s given the command y_gc (m) and the value of the a2·x' term (N/s).
  RTHS_INLINE void derivative(std::span<const L, kNumStates> s, const L& y_gc_m, const L& a2_velocity_term,
                  std::span<L, kNumStates> ds) const {
    const L error_m = gain_ * y_gc_m - s[kDisplacement];
    ds[kValve] = s[kValveRate];
    ds[kValveRate] = a1b0_ * error_m - b1_ * s[kValveRate] - b2_ * s[kValve];
    ds[kForce] = -a3_ * s[kForce] + s[kValve] - a2_velocity_term;
    ds[kDisplacement] = s[kVelocity];
    ds[kVelocity] = (clipped_force(s[kForce]) - c_ * s[kVelocity] - k_ * s[kDisplacement]) * inv_m_;
  }

 private:
  L a1b0_, a2_, a3_, b1_, b2_, gain_, inv_m_, c_, k_, limit_, minus_limit_;
};

/// The transfer system of one run.
using TransferSystem = BasicTransferSystem<double>;

}  // namespace rths
