// One (case, motion, intensity) combination: everything a run needs that does not depend on the
// sampled plant or the controller, built once and shared by every run of it (read-only).
#pragma once

#include <string>
#include <vector>

#include "rths/huge_page_allocator.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/model/reference_response.hpp"
#include "rths/model/structure_case.hpp"
#include "rths/types.hpp"

namespace rths {

struct Scenario {
  StructureCase structure;
  std::string motion_name;
  double intensity = 0.4;          ///< scale on the record (dimensionless)
  double dt_s = kDt_s;             ///< loop step, s
  TickSeries a_g_half_steps_mps2;  ///< intensity·a_g at j·dt/2, j = 0..2(N − 1)
  ReferenceResponse reference;     ///< exact response of the unpartitioned structure

  /// Number of ticks N.
  int num_ticks() const { return static_cast<int>((a_g_half_steps_mps2.size() + 1) / 2); }

  /// Samples the motion on the loop's grid and computes the reference response.
  /// Throws InputError for a non-finite intensity or dt ≤ 0.
  static Scenario make(StructureCase structure, const GroundMotion& motion, double intensity,
                       double dt_s = kDt_s);
};

}  // namespace rths
