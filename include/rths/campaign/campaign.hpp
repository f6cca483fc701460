// Room campaign/ (campaign.hpp, campaign_runner.hpp, shard_merge.hpp, results_so_far.hpp): a
// study run — its runs numbered and batched, executed in parallel, journalled and resumed,
// sharded over processes and merged, and read back while it runs. It uses study/ and the rooms
// below; tune/ and the command line use it.
//
// A study turned into runs: every (sample, controller, case, motion), each a pure function of
// the study and its indices. The runner executes these in any order on any thread; replaying
// one (`rths simulate --study`) gives the same numbers bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/model/structure_case.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/io/run_index.hpp"
#include "rths/study/study.hpp"

namespace rths {


class Campaign {
 public:
  /// Samples every plant and reads every case and motion; the controllers are the study's,
  /// built when it was read. Throws InputError for files that cannot be read.
  explicit Campaign(Study study);

  const Study& study() const { return study_; }
  /// The numbering of the runs (run_index.hpp).
  const RunIndex& runs() const { return runs_; }
  std::uint64_t num_runs() const { return runs_.num_runs(); }
  std::uint64_t num_samples() const { return study_.num_samples(); }
  std::uint64_t run_index(const RunKey& k) const { return runs_.index(k); }
  RunKey run_key(std::uint64_t index) const { return runs_.key(index); }

  /// The plant of sample i: nominal for sample 0 when the study has a nominal sample;
  /// otherwise the study's distributions at design point i (− 1).
  const PlantParameters& plant(std::uint64_t sample) const { return plants_.at(sample); }
  /// The values of the study's parameters (Study::parameters: a3, beta1, beta2, ke, then any
  /// optional one the study samples) in sample i, as the results file stores them.
  std::vector<double> parameter_values(std::uint64_t sample) const;
  bool is_nominal(std::uint64_t sample) const { return study_.nominal_sample && sample == 0; }

  /// Sensor-noise realisation of a run: depends on (seed, sample, case label, motion label),
  /// not on the controller, so every controller meets the same noise on the same plant.
  NoiseKey noise_key(const RunKey& k) const;
  /// The run's options with the study's and the controller entry's settings.
  SimulationOptions options(const RunKey& k, bool record_history) const;
  PlantParameters run_plant(const RunKey& k) const;
  const Controller& controller(std::uint32_t i) const { return *study_.controllers.at(i).controller; }
  /// The scenario of (case, motion) (the sampled record and the exact reference response),
  /// prepared on first use — once, whichever threads ask — and kept until release_scenario.
  /// Hold the pointer while using it.
  std::shared_ptr<const Scenario> scenario(std::uint32_t case_index, std::uint32_t motion) const;
  /// Drops the campaign's copy of a scenario (the runner does when the last pending run of it
  /// is done, so that a study holds a few of its scenarios at a time, not all); a later
  /// scenario() prepares it again, with the same values.
  void release_scenario(std::uint32_t case_index, std::uint32_t motion) const;
  /// True while the campaign holds the scenario of (case, motion) (for tests and diagnostics).
  bool holds_scenario(std::uint32_t case_index, std::uint32_t motion) const;
  /// Scenarios are numbered case-major (case · M + motion), 0 .. num_scenarios() − 1.
  std::size_t num_scenarios() const { return cases_.size() * motions_.size(); }
  std::size_t scenario_index(const RunKey& k) const { return static_cast<std::size_t>(k.case_index) * motions_.size() + k.motion; }

  /// Runs one (never throws for numerical trouble; see simulate()). With [stability]
  /// delay_tolerance it records delay_tolerance_ms, except with record_history (a replay for the
  /// time histories, whose record is the campaign's already).
  SimulationResult run(const RunKey& k, bool record_history = false) const;
  /// Runs several of one (controller, case, motion) together in the batched kernel when the
  /// controller has a batched form (kBatchLanes at a time), else one by one; each result equals
  /// run(key) bitwise. Never throws for numerical trouble or invalid plants; a defect of the
  /// kernel (std::logic_error) or out of memory propagates.
  std::vector<SimulationResult> run_batch(std::span<const RunKey> keys) const;
  /// The same with another controller in place of entry k.controller's (whose settings, such as
  /// fidelity and plant gain, still apply): how `rths tune` evaluates a parameter set on the
  /// study's plants and noise.
  SimulationResult run(const RunKey& k, const Controller& controller, bool record_history = false) const;
  std::vector<SimulationResult> run_batch(std::span<const RunKey> keys, const Controller& controller) const;
  /// Runs plants that are not the study's samples — up to kBatchLanes of them together in the
  /// batched kernel — for entry `controller` (its settings apply: fidelity, tracking signal,
  /// plant gain) on (case, motion), all with the sensor noise of `noise`: how `rths
  /// reliability` evaluates the points its estimators ask for, and the Python and MATLAB
  /// interfaces run theirs. Each result equals the run of that plant alone, bitwise; with
  /// `record_history` each is run alone and keeps its time histories. Each records its
  /// delay_tolerance_ms when the study's [stability] asks for it or `delay_tolerance` is true.
  std::vector<SimulationResult> run_plants(std::uint32_t controller, std::uint32_t case_index, std::uint32_t motion,
                                           std::span<const PlantParameters> plants, const NoiseKey& noise,
                                           bool record_history = false, bool delay_tolerance = false) const;
  /// The values of the study's parameters in `plant` (as parameter_values for a sample).
  std::vector<double> parameter_values_of(const PlantParameters& plant) const;
  /// The plant whose varying parameters (Study::varying_parameters, in order) are the
  /// distributions' quantiles at `unit` (points of (0, 1)); the fixed ones at their values.
  PlantParameters plant_at(std::span<const double> unit) const;

  /// Whether the runs of controller i go through the batched kernel.
  bool batched(std::uint32_t controller) const;

 private:
  Study study_;
  RunIndex runs_;
  std::vector<PlantParameters> plants_;
  std::vector<StructureCase> cases_;
  std::vector<GroundMotion> motions_;
  struct ScenarioHolder {
    std::mutex mutex;
    std::shared_ptr<const Scenario> scenario;  // null until prepared, and after a release
  };
  std::unique_ptr<ScenarioHolder[]> scenarios_;  // case-major: case · M + motion
  ScenarioHolder& holder(std::uint32_t case_index, std::uint32_t motion) const;
};

}  // namespace rths
