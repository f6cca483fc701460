#include "rths/reliability/engine_limit_state.hpp"

#include <algorithm>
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
    : campaign_(campaign), controller_(controller), case_(case_index), motion_(motion), failure_(std::move(failure)),
      noise_(noise), dimension_(campaign.study().varying_parameters().size()) {}

PlantParameters EngineLimitState::plant(std::span<const double> u) const {
  std::vector<double> unit(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) unit[k] = unit_of(u[k]);
  return campaign_.plant_at(unit);
}

SimulationResult EngineLimitState::run(std::span<const double> u) const {
  const PlantParameters p = plant(u);
  return campaign_.run_plants(controller_, case_, motion_, std::span<const PlantParameters>(&p, 1), noise_).front();
}

void EngineLimitState::evaluate(std::span<const double> u, std::span<double> g) {
  const std::size_t n = g.size(), d = dimension_;
  std::vector<PlantParameters> plants(n);
  for (std::size_t i = 0; i < n; ++i) plants[i] = plant(u.subspan(i * d, d));
  const std::size_t chunks = (n + kBatchLanes - 1) / kBatchLanes;
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    const std::size_t first = c * kBatchLanes, count = std::min<std::size_t>(kBatchLanes, n - first);
    const auto runs = campaign_.run_plants(controller_, case_, motion_,
                                           std::span<const PlantParameters>(plants.data() + first, count), noise_);
    for (std::size_t i = 0; i < count; ++i) g[first + i] = limit_state_value(failure_, runs[i]);
  });
}

NoiseKey reliability_noise(const Study& study, std::uint32_t case_index, std::uint32_t motion) {
  std::uint64_t stream = stable_hash("reliability case:" + study.cases.at(case_index).label);
  stream ^= stable_hash("motion:" + study.motions.at(motion).label) * 0x9e3779b97f4a7c15ull;
  return {study.reliability ? study.reliability->seed : study.seed, stream};
}

}  // namespace rths
