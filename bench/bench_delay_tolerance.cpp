// What delay_tolerance_ms costs (rths/stability/delay_tolerance.hpp): for each built-in controller,
// 16 plants spread around the benchmark's nominal values, case 1, El Centro, in batches of 8 as a
// campaign runs them, each with its stability margins: the runs alone, then the same runs with
// their tolerance searched (the cap 30 ms: 122 ticks; PI-P's exact margin probed first). Prints both times and the search's cost in runs' time per run, (with −
// runs)/runs: the goal is at most 8 (the bisection's probes; one that fails stops early).
//
//   build/rths_bench_delay_tolerance
#include <chrono>
#include <fmt/core.h>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/stability/delay_tolerance.hpp"
#include "rths/stability/stability_margins.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  using namespace rths;
  const Scenario scenario = Scenario::make(StructureCase::benchmark(1), GroundMotion::benchmark("el-centro"), 0.4);
  constexpr int kPlants = 16;
  std::vector<PlantParameters> plants(kPlants);
  std::vector<SimulationOptions> options(kPlants);
  for (int i = 0; i < kPlants; ++i) {  // a deterministic spread over ±2 standard deviations
    const double u = 2.0 * (static_cast<double>((i * 7919) % 1000) / 999.0) - 1.0;
    plants[static_cast<std::size_t>(i)].specimen_stiffness_N_per_m = 1.19e6 + 2.0 * 5e4 * u;
    options[static_cast<std::size_t>(i)].noise_key = {1, static_cast<std::uint64_t>(i)};
  }
  fmt::print("{} plants, case 1, El Centro, batches of {}, one thread\n", kPlants, kBatchLanes);
  fmt::print("{:>10} {:>10} {:>20} {:>22} {:>16}\n", "controller", "runs (s)", "with tolerance (s)",
             "search / run (runs)", "mean tolerance");
  for (const char* type : {"pi-p", "smc", "amb", "nsmc", "asmc"}) {
    ControllerSpec spec;
    spec.type = type;
    const auto controller = make_controller(spec, ControllerContext{});
    std::vector<SimulationResult> runs;
    const auto t0 = std::chrono::steady_clock::now();
    for (int start = 0; start < kPlants; start += static_cast<int>(kBatchLanes)) {
      const std::span<const PlantParameters> part(plants.data() + start, kBatchLanes);
      const std::span<const SimulationOptions> o(options.data() + start, kBatchLanes);
      for (auto& r : simulate_batch(scenario, part, *controller, o)) runs.push_back(std::move(r));
      for (std::size_t i = 0; i < kBatchLanes; ++i) {  // as a campaign records them after each run
        record_stability_margins(scenario.structure, scenario.dt_s, part[i], *controller, Fidelity::kExact,
                                 runs[static_cast<std::size_t>(start) + i]);
      }
    }
    const double alone = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    for (int start = 0; start < kPlants; start += static_cast<int>(kBatchLanes)) {
      std::vector<SimulationResult> part = simulate_batch(
          scenario, std::span<const PlantParameters>(plants.data() + start, kBatchLanes), *controller,
          std::span<const SimulationOptions>(options.data() + start, kBatchLanes));
      for (std::size_t i = 0; i < kBatchLanes; ++i) {
        record_stability_margins(scenario.structure, scenario.dt_s, plants[static_cast<std::size_t>(start) + i],
                                 *controller, Fidelity::kExact, part[i]);
      }
      record_delay_tolerances(part, std::span<const PlantParameters>(plants.data() + start, kBatchLanes),
                              std::span<const SimulationOptions>(options.data() + start, kBatchLanes), scenario,
                              *controller, DelayToleranceOptions{});
      for (std::size_t i = 0; i < part.size(); ++i) runs[static_cast<std::size_t>(start) + i] = std::move(part[i]);
    }
    const double with = seconds_since(t1);
    double mean_ms = 0.0;
    for (const auto& r : runs) mean_ms += r.delay_tolerance_ms / kPlants;
    fmt::print("{:>10} {:>10.3f} {:>20.3f} {:>22.2f} {:>13.2f} ms\n", type, alone, with, (with - alone) / alone, mean_ms);
  }
  return 0;
}
