// The added command delay a run tolerates, by simulation (docs/model.md §13): the largest whole
// number of loop ticks of command delay, added to the plant's own command_delay_ms, with which the
// same run (plant, sensor noise, motion, controller) still finishes ok (RunStatus::kOk). Found by
// bisection over [0, cap]: it assumes that a run ok with d ticks is ok with fewer (the scan of
// tests/test_delay_tolerance.cpp checks that on sampled plants of every built-in controller).
//
// Unlike delay_margin_ms (the linearised loop at rest, stability_margins.hpp), this is the test
// itself: the non-smooth and adaptive laws (SMC, NSMC, AMB, ASMC) are simulated as they are.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

struct DelayToleranceOptions {
  /// The search's cap, ms (> 0, at most kMaxDelay_ms): no run is tried with more added delay; a
  /// run still ok with the cap's whole ticks records the cap and is marked capped. Study key
  /// [stability] max_delay_ms.
  double max_delay_ms = 30.0;
  static constexpr double kMaxDelay_ms = 500.0;

  /// The cap in whole ticks of dt_s: floor(max_delay_ms / 1000 / dt_s), at least 1.
  int cap_ticks(double dt_s) const;
  /// False, with `why` naming the field and its value, when a value is out of range.
  bool IsValid(std::string* why) const;
};

/// One run's tolerance.
struct DelayTolerance {
  /// The largest whole-tick added delay with which the run finished ok (0 ... cap); −1 when the
  /// run is not ok without added delay (it tolerates none: its value ranks below every other).
  int ticks = -1;
  bool capped = false;  ///< ok with the cap's ticks: the tolerance is at least the cap
  int runs = 0;         ///< simulations the search ran, besides the run itself
  /// ticks · dt_s, ms (−dt_s when ticks = −1).
  double ms(double dt_s) const { return ticks * dt_s * 1e3; }
};

/// `plant` with `added_ticks` whole loop ticks of command delay beyond its own
/// (command_delay_ticks(dt_s) + added_ticks ticks in all).
PlantParameters with_added_command_delay(const PlantParameters& plant, int added_ticks, double dt_s);

/// Simulates the runs `runs` (indices into the search's plants) with `plants` (the same runs'
/// plants with their added delay) and says, per run, whether it finished ok. Called with at most
/// `batch` runs at a time.
using DelayProbe = std::function<std::vector<bool>(std::span<const std::size_t> runs,
                                                   std::span<const PlantParameters> plants)>;

/// The tolerance of each run i, whose run without added delay finished ok when base_ok[i], by
/// bisection over [0, cap ticks] (cap + 1 taken as not ok: at most ⌈log₂(cap + 1)⌉ probes, 7 for
/// the default cap), all runs in lockstep (each step probes every run still searching, `batch` at
/// a time, so that a batched kernel can take them together). hints[i] ≥ 0 (optional: empty for
/// none) is probed first, then the tick after it when it is ok or before it when it is not; the
/// bisection goes on within what they leave. Each run's answer depends on its own outcomes only:
/// it is the same whatever the other runs or the batch size, and, where the outcome is monotone in
/// the delay, whatever the hint. Throws what `probe` throws, and InputError for bad options.
std::vector<DelayTolerance> find_delay_tolerances(std::span<const PlantParameters> plants, const std::vector<bool>& base_ok,
                                                  double dt_s, const DelayToleranceOptions& options,
                                                  const DelayProbe& probe, std::size_t batch,
                                                  std::span<const int> hints = {});

/// Each run's delay_tolerance_ms and delay_tolerance_capped into `runs` (already simulated with
/// plants[i] and options[i]: their status says whether they are ok without added delay), as
/// every campaign run with [stability] delay_tolerance and `rths simulate --delay-tolerance`
/// record it. The probes are the same runs (plant, noise key, options, no history) with more
/// delay: kBatchLanes at a time in the batched kernel when the controller has a batched form
/// (each lane's outcome is its run's alone, so a tolerance does not depend on which runs share a
/// batch), else one by one; a probe that throws counts as not ok. A run whose margins are exact
/// (margin_basis kExact) probes its delay margin's whole ticks first.
void record_delay_tolerances(std::span<SimulationResult> runs, std::span<const PlantParameters> plants,
                             std::span<const SimulationOptions> options, const Scenario& scene,
                             const Controller& controller, const DelayToleranceOptions& tolerance);

}  // namespace rths
