// One run of PI-P or SMC on the 1-lane loop (loop.hpp with L = double), compiled once per
// instruction set by Highway like the batched kernel (foreach_target re-includes this file for
// each target) and dispatched at run time: the same scalar IEEE operations in every target (no
// fused multiply-add), with its rounding instruction in PI-P's quantizers (SSE4.1's roundsd) and
// its three-operand encodings. A file of its own, without the kernel's -fno-trapping-math: with
// it, GCC computes SMC's boundary-layer division at every stage instead of only when it is used,
// and that division sits in the law's chain of operations.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simulation/single_run.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <span>
#include <utility>

#include "simulation/laws.hpp"
#include "simulation/loop.hpp"
#include "simulation/single_run.hpp"

#ifndef RTHS_SINGLE_RUN_TYPES
#define RTHS_SINGLE_RUN_TYPES
namespace rths {
/// What one run needs.
struct SingleJob {
  const Scenario* scenario;
  const Controller* controller;
  const SimulationOptions* options;
  const PlantParameters* plant;
};
}  // namespace rths
#endif

HWY_BEFORE_NAMESPACE();
namespace rths {
namespace HWY_NAMESPACE {

/// This target's name for the 1-lane loop's Philox (Random123's, as for every single run), so
/// that each target's Loop is a type of its own, as the batched kernel's are.
struct SinglePhilox : loop::ScalarPhilox {};

template <class Law>
SimulationResult run_single(const SingleJob& job, const Law& law) {
  const std::span<const PlantParameters> plant(job.plant, 1);
  const std::span<const NoiseKey> key(&job.options->noise_key, 1);
  return std::move(loop::Loop<double, Law, SinglePhilox>(*job.scenario, plant, key, law, *job.options).run()[0]);
}

/// The run in this target's instructions; *done = false for a controller other than PI-P and SMC.
void RunSingle(const SingleJob& job, SimulationResult* out, bool* done) {
  *done = loop::with_fast_law(*job.controller, loop::BuiltInFastLaws{}, [&](auto entry, const auto& c) {
    using Law = typename decltype(entry)::template Law<double>;
    *out = run_single(job, Law(c));
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace rths
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rths {

HWY_EXPORT(RunSingle);

bool simulate_built_in(const Scenario& scenario, const PlantParameters& plant, const Controller& controller,
                       const SimulationOptions& options, SimulationResult& out) {
  bool done = false;
  HWY_DYNAMIC_DISPATCH(RunSingle)(SingleJob{&scenario, &controller, &options, &plant}, &out, &done);
  return done;
}

}  // namespace rths
#endif  // HWY_ONCE
