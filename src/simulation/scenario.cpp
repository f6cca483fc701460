#include "rths/simulation/scenario.hpp"

#include <cmath>
#include <utility>

#include "rths/error.hpp"

namespace rths {

Scenario Scenario::make(StructureCase structure, const GroundMotion& motion, double intensity,
                        double dt_s) {
  if (!std::isfinite(intensity)) throw InputError("intensity must be a finite number");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw InputError("dt must be > 0");
  if (motion.num_ticks(dt_s) < 64) {
    throw InputError("motion '" + motion.name() + "' lasts " + std::to_string(motion.duration_s()) +
                     " s: too short for the criteria (at least 64 ticks are needed)");
  }
  Scenario s;
  s.structure = std::move(structure);
  s.motion_name = motion.name();
  s.intensity = intensity;
  s.dt_s = dt_s;
  s.a_g_half_steps_mps2 = motion.sample_half_steps(intensity, dt_s);
  s.reference = compute_reference_response(s.structure, s.a_g_half_steps_mps2, dt_s);
  return s;
}

}  // namespace rths
