// Speed of the virtual RTHS loop on one core: El Centro, case 1, per controller, the 1-lane path
// (one run, simulate()) and the batched kernel (kBatchLanes runs on kBatchLanes plants at once,
// simulate_batch()), measured in the same process, with their ratio.
// Every instruction set this machine runs, one after the other (each in its own process), unless
// RTHS_SIMD_TARGET names one. Targets on the 2-core CI machine kind: batched PI-P >= 3.5x the
// 1-lane path and >= 20 M ticks/s with AVX2, >= 50 M ticks/s with AVX-512.
// Usage: rths_bench_simulation [repetitions (default 7)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <string>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/simulation.hpp"
#include "simulation/noise_cache.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

/// Without RTHS_SIMD_TARGET: this program again for each instruction set the machine runs (the
/// choice is made once per process), so that one run prints them all.
int run_every_target(const char* repetitions) {
  int failed = 0;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  for (const auto& target : rths::simd_targets_supported()) {
    std::fflush(stdout);
    const std::string cmd = fmt::format("RTHS_SIMD_TARGET={} '{}' {}", target, self, repetitions);
    if (std::system(cmd.c_str()) != 0) ++failed;
  }
  return failed == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  if (!std::getenv("RTHS_SIMD_TARGET")) return run_every_target(argc > 1 ? argv[1] : "7");
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const auto t0 = Clock::now();
  const rths::Scenario scenario = rths::Scenario::make(rths::StructureCase::benchmark(1),
                                                       rths::GroundMotion::benchmark("el-centro"), 0.4);
  const double setup_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const double ticks = scenario.num_ticks();
  fmt::print("scenario setup (record sampling + exact reference response): {:.1f} ms, {} ticks\n", setup_ms,
             scenario.num_ticks());
  fmt::print("SIMD targets compiled: {}; in use: {}; {} lanes per batch\n",
             fmt::format("{}", fmt::join(rths::simd_targets_compiled(), ", ")), rths::simd_target_in_use(),
             rths::kBatchLanes);
  // Plants as a campaign draws them: around the nominal one.
  std::vector<rths::PlantParameters> plants(rths::kBatchLanes);
  for (std::size_t i = 0; i < plants.size(); ++i) {
    plants[i].a3_per_s = 3.3 + 0.1 * static_cast<double>(i) - 0.35;
    plants[i].specimen_stiffness_N_per_m = 1.19e6 + 1e4 * static_cast<double>(i);
  }
  for (const std::string type : {"pi-p", "smc", "amb", "nsmc", "asmc"}) {
    rths::ControllerSpec spec;
    spec.type = type;
    const auto controller = rths::make_controller(spec, rths::ControllerContext{});
    std::vector<double> single_s, batch_s, shared_s, quiet_s;
    double checksum = 0.0;
    for (int r = 0; r < repetitions; ++r) {
      std::vector<rths::SimulationOptions> options(plants.size());
      for (std::size_t i = 0; i < options.size(); ++i) options[i].noise_key = {1, static_cast<std::uint64_t>(r * 64 + i)};
      auto start = Clock::now();
      const auto one = rths::simulate(scenario, plants[0], *controller, options[0]);
      single_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
      start = Clock::now();
      const auto batch = rths::simulate_batch(scenario, plants, *controller, options);
      batch_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
      checksum += one.criteria[1] + batch[0].criteria[1];
      // The same batch twice with a noise cache lent to the thread, the second reading the noise
      // the first generated, as a campaign's second controller on the same plants reads the
      // first one's (src/simulation/noise_cache.hpp).
      rths::loop::NoiseCachePool pool;
      const rths::loop::NoiseCacheLease lease(pool);
      rths::simulate_batch(scenario, plants, *controller, options);
      start = Clock::now();
      const auto shared = rths::simulate_batch(scenario, plants, *controller, options);
      shared_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
      if (shared[0].criteria[1] != batch[0].criteria[1]) {
        fmt::print(stderr, "the batch with the noise read from the cache differs\n");
        return 1;
      }
      // The same batch without sensor noise, interleaved: what the noise costs.
      for (auto& o : options) o.noise.enabled = false;
      start = Clock::now();
      rths::simulate_batch(scenario, plants, *controller, options);
      quiet_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    }
    const double single = ticks / median(single_s), batched = ticks * plants.size() / median(batch_s);
    fmt::print("{:<5} 1-lane {:>6.2f} ms per run, {:>6.2f} M ticks/s | batched {:>6.2f} ms per {} runs, {:>6.2f} M "
               "ticks/s | ratio {:.2f}x  (median of {}; checksum {:.3f})\n",
               type, 1e3 * median(single_s), single / 1e6, 1e3 * median(batch_s), plants.size(), batched / 1e6,
               batched / single, repetitions, checksum);
    const double lane_ticks = ticks * static_cast<double>(plants.size());
    fmt::print("{:<5} batched without noise {:>6.2f} ms per {} runs: the noise costs {:.2f} ns per lane-tick of {:.2f}\n",
               type, 1e3 * median(quiet_s), plants.size(), 1e9 * (median(batch_s) - median(quiet_s)) / lane_ticks,
               1e9 / batched);
    fmt::print("{:<5} batched with the noise of an earlier batch {:>6.2f} ms per {} runs, {:>6.2f} M ticks/s: "
               "{:.2f} ns per lane-tick saved\n",
               type, 1e3 * median(shared_s), plants.size(), lane_ticks / median(shared_s) / 1e6,
               1e9 * (median(batch_s) - median(shared_s)) / lane_ticks);
  }
  return 0;
}
