// The engine as a limit-state model: a point u of the standard normal space of the study's
// varying parameters is the plant whose parameters are the distributions' quantiles at Φ(u)
// (the mapping the samplers use), run for one controller entry, case and motion; g(u) is the
// run's limit-state value for the study's failure events (study/failure_event.hpp). Every run
// meets the same sensor noise, one realisation per (case, motion) from the reliability seed, so
// that g is a function of the plant alone. Points are run in parallel, up to kBatchLanes
// together through the batched kernel; a point's g does not depend on its batch.
//
// A plant may also be run on several (case, motion) scenarios: g is then the smallest of their
// values (a series system: the plant fails when any of its tests does), as the tuner's
// validation asks of a controller across a study's cases and motions.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rths/campaign/campaign.hpp"
#include "rths/reliability/limit_state_model.hpp"
#include "rths/study/failure_event.hpp"

namespace rths {

class EngineLimitState final : public LimitStateModel {
 public:
  /// One test of a plant: a case, a motion and the sensor noise of its runs.
  struct Scenario {
    std::uint32_t case_index = 0, motion = 0;
    NoiseKey noise;
  };

  EngineLimitState(const Campaign& campaign, std::uint32_t controller, std::uint32_t case_index, std::uint32_t motion,
                   std::vector<FailureEvent> failure, NoiseKey noise);
  /// g = the smallest value over `scenarios` (at least one).
  EngineLimitState(const Campaign& campaign, std::uint32_t controller, std::vector<Scenario> scenarios,
                   std::vector<FailureEvent> failure);

  /// Runs per point: the number of scenarios.
  std::size_t runs_per_point() const { return scenarios_.size(); }

  std::size_t dimension() const override { return dimension_; }
  /// On the calling TBB context (run it in an arena to bound the threads).
  void evaluate(std::span<const double> u, std::span<double> g) override;

  /// The plant of u.
  PlantParameters plant(std::span<const double> u) const;
  /// The run of u in the first scenario (for the design point's record).
  SimulationResult run(std::span<const double> u) const;

 private:
  const Campaign& campaign_;
  std::uint32_t controller_;
  std::vector<Scenario> scenarios_;
  std::vector<FailureEvent> failure_;
  std::size_t dimension_;
};

/// The sensor noise of the reliability runs of (case, motion): from the [reliability] seed.
NoiseKey reliability_noise(const Study& study, std::uint32_t case_index, std::uint32_t motion);

/// Every (case, motion) of the study, each with its reliability_noise.
std::vector<EngineLimitState::Scenario> every_scenario(const Study& study);

}  // namespace rths
