// One run of a built-in controller on the 1-lane loop, compiled once per instruction set and
// dispatched like the batched kernel (single_run.cpp): simulate()'s path for PI-P and SMC.
#pragma once

#include "rths/control/controller.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

/// Simulates one run of PI-P or SMC with the best instruction set this machine has (or the one
/// RTHS_SIMD_TARGET pins) into `out`, and returns true; returns false, leaving `out` alone, for
/// any other controller. The inputs are checked, and RTHS_SIMD_TARGET applied, by the caller
/// (simulate()'s check_run_inputs calls simd_target_in_use()). Every target computes
/// the same bits: scalar IEEE operations, no fused multiply-add.
bool simulate_built_in(const Scenario& scenario, const PlantParameters& plant, const Controller& controller,
                       const SimulationOptions& options, SimulationResult& out);

}  // namespace rths
