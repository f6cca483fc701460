// A study turned into runs: every (sample, controller, case, motion), each a pure function of
// the study and its indices. The runner executes these in any order on any thread; replaying
// one (`rths simulate --study`) gives the same numbers bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/study/study.hpp"

namespace rths {

/// Indices of one run. Runs are numbered sample-major:
/// index = ((sample · C + controller) · K + case) · M + motion.
struct RunKey {
  std::uint64_t sample = 0;
  std::uint32_t controller = 0;
  std::uint32_t case_index = 0;
  std::uint32_t motion = 0;
};

inline constexpr int kNumUncertainParameters = 4;  // a3, beta1, beta2, ke

class Campaign {
 public:
  /// Builds the controllers, samples every plant and prepares every (case, motion) scenario
  /// (in parallel). Throws InputError for files that cannot be read.
  explicit Campaign(Study study);

  const Study& study() const { return study_; }
  std::uint64_t num_runs() const;
  std::uint64_t num_samples() const { return study_.num_samples(); }
  std::uint64_t run_index(const RunKey& k) const;
  RunKey run_key(std::uint64_t index) const;

  /// The plant of sample i: nominal for sample 0 when the study has a nominal sample;
  /// otherwise the study's distributions at design point i (− 1).
  const PlantParameters& plant(std::uint64_t sample) const { return plants_.at(sample); }
  /// a3, beta1, beta2, ke of sample i (the values stored in the results file).
  std::array<double, kNumUncertainParameters> parameter_values(std::uint64_t sample) const;
  bool is_nominal(std::uint64_t sample) const { return study_.nominal_sample && sample == 0; }

  /// Sensor-noise realisation of a run: depends on (seed, sample, case label, motion label),
  /// not on the controller, so every controller meets the same noise on the same plant.
  NoiseKey noise_key(const RunKey& k) const;
  /// The run's options with the study's and the controller entry's settings.
  SimulationOptions options(const RunKey& k, bool record_history) const;
  PlantParameters run_plant(const RunKey& k) const;
  const Controller& controller(std::uint32_t i) const { return *controllers_.at(i); }
  const Scenario& scenario(std::uint32_t case_index, std::uint32_t motion) const;

  /// Runs one (never throws for numerical trouble; see simulate()).
  SimulationResult run(const RunKey& k, bool record_history = false) const;

 private:
  Study study_;
  std::vector<std::shared_ptr<Controller>> controllers_;
  std::vector<PlantParameters> plants_;
  std::vector<Scenario> scenarios_;  // case-major: case · M + motion
};

}  // namespace rths
