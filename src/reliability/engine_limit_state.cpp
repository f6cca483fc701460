#include "rths/reliability/engine_limit_state.hpp"

#include <algorithm>
#include <stdexcept>
#include <tbb/parallel_for.h>

#include "rths/reliability/standard_normal.hpp"
#include "rths/stats/counter_random.hpp"

namespace rths {
namespace {

/// Φ(u) kept inside (0, 1), so that every distribution's quantile is finite.
double unit_of(double u) { return std::clamp(normal_cdf(u), 1e-300, 1.0 - 1e-16); }

}  // namespace

EngineLimitState::EngineLimitState(const Campaign& campaign, std::uint32_t controller, std::uint32_t case_index,
                                   std::uint32_t motion, std::vector<FailureEvent> failure, NoiseKey noise)
    : EngineLimitState(campaign, controller, {Scenario{case_index, motion, noise}}, std::move(failure)) {}

EngineLimitState::EngineLimitState(const Campaign& campaign, std::uint32_t controller, std::vector<Scenario> scenarios,
                                   std::vector<FailureEvent> failure)
    : campaign_(campaign), controller_(controller), scenarios_(std::move(scenarios)), failure_(std::move(failure)),
      dimension_(campaign.study().varying_parameters().size()) {
  if (scenarios_.empty()) throw std::logic_error("EngineLimitState: no scenario");
}

PlantParameters EngineLimitState::plant(std::span<const double> u) const {
  std::vector<double> unit(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) unit[k] = unit_of(u[k]);
  return campaign_.plant_at(unit);
}

SimulationResult EngineLimitState::run(std::span<const double> u) const {
  const PlantParameters p = plant(u);
  const Scenario& s = scenarios_.front();
  return campaign_.run_plants(controller_, s.case_index, s.motion, std::span<const PlantParameters>(&p, 1), s.noise, false,
                              needs_delay_tolerance(failure_))
      .front();
}

void EngineLimitState::evaluate(std::span<const double> u, std::span<double> g) {
  const std::size_t n = g.size(), d = dimension_, k = scenarios_.size();
  std::vector<PlantParameters> plants(n);
  for (std::size_t i = 0; i < n; ++i) plants[i] = plant(u.subspan(i * d, d));
  const std::size_t chunks = (n + kBatchLanes - 1) / kBatchLanes;
  std::vector<double> values(n * k);  // values[s · n + i]: point i in scenario s
  tbb::parallel_for(std::size_t{0}, chunks * k, [&](std::size_t job) {
    const Scenario& s = scenarios_[job / chunks];
    const std::size_t first = (job % chunks) * kBatchLanes, count = std::min<std::size_t>(kBatchLanes, n - first);
    const auto runs = campaign_.run_plants(controller_, s.case_index, s.motion,
                                           std::span<const PlantParameters>(plants.data() + first, count), s.noise,
                                           false, needs_delay_tolerance(failure_));
    for (std::size_t i = 0; i < count; ++i) values[(job / chunks) * n + first + i] = limit_state_value(failure_, runs[i]);
  });
  for (std::size_t i = 0; i < n; ++i) {
    g[i] = values[i];
    for (std::size_t s = 1; s < k; ++s) g[i] = std::min(g[i], values[s * n + i]);
  }
}

NoiseKey reliability_noise(const Study& study, std::uint32_t case_index, std::uint32_t motion) {
  std::uint64_t stream = stable_hash("reliability case:" + study.cases.at(case_index).label);
  stream ^= stable_hash("motion:" + study.motions.at(motion).label) * 0x9e3779b97f4a7c15ull;
  return {study.reliability ? study.reliability->seed : study.seed, stream};
}

std::vector<EngineLimitState::Scenario> every_scenario(const Study& study) {
  std::vector<EngineLimitState::Scenario> out;
  for (std::uint32_t c = 0; c < study.cases.size(); ++c) {
    for (std::uint32_t m = 0; m < study.motions.size(); ++m) out.push_back({c, m, reliability_noise(study, c, m)});
  }
  return out;
}

}  // namespace rths
