// The batched kernel: up to kBatchLanes runs of one controller entry on one scenario (case and
// motion), each with its own plant and sensor noise, simulated together in the lanes of vector
// instructions. The instruction set is chosen at run time (Google Highway's dynamic dispatch:
// AVX-512, AVX2, SSE4 or the portable baseline); RTHS_SIMD_TARGET=baseline in the environment pins
// the lowest, RTHS_SIMD_TARGET=<name> (as simd_targets_compiled() spells it) a given one. Every
// run's J1–J9, status and message are bitwise those of simulate() alone, whatever the lane, the
// batch, its size or the instruction set.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

/// True when the kernel has a lane form of this controller (PI-P and SMC); other controllers
/// (plug-ins) run one run at a time through simulate().
bool has_batched_form(const Controller& controller);

/// Simulates runs i = 0 .. plants.size() − 1 (at most kBatchLanes) with plants[i] and the noise
/// key of options[i]; the options must agree in everything else and must not record histories.
/// Each result equals simulate(scenario, plants[i], controller, options[i]); a plant that is not
/// valid gives that run status kError with the reason, as a campaign records it. Throws
/// InputError for invalid options, options that differ between runs in anything but the noise
/// key (naming the option and the run), or a controller without a batched form; any other
/// exception is a defect of the kernel or out of memory.
std::vector<SimulationResult> simulate_batch(const Scenario& scenario, std::span<const PlantParameters> plants,
                                             const Controller& controller, std::span<const SimulationOptions> options);

/// The instruction sets the kernel was compiled for, best first (e.g. "AVX3", "AVX2", "SSE4",
/// "EMU128"), and the one in use on this machine under RTHS_SIMD_TARGET. Throws InputError when
/// RTHS_SIMD_TARGET names a target that is not compiled or not supported here.
std::vector<std::string> simd_targets_compiled();
std::string simd_target_in_use();
/// The compiled instruction sets this machine can run, best first (the values RTHS_SIMD_TARGET
/// may name here, besides "baseline").
std::vector<std::string> simd_targets_supported();

}  // namespace rths
