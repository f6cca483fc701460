// Speed of one virtual RTHS run: El Centro, case 1, nominal plant, per controller, on one core.
// Prints ticks/s and ms per run (median of the repetitions). Target on the 2-core CI machine:
// PI-P >= 5e6 ticks/s (<= 35 ms per run), SMC >= 3e6 ticks/s.
// Usage: rths_bench_simulation [repetitions (default 15)]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fmt/core.h>
#include <string>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/simulation/simulation.hpp"

int main(int argc, char** argv) {
  using clock = std::chrono::steady_clock;
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const auto t0 = clock::now();
  const rths::Scenario scenario = rths::Scenario::make(rths::StructureCase::benchmark(1),
                                                       rths::GroundMotion::benchmark("el-centro"), 0.4);
  const double setup_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  fmt::print("scenario setup (record sampling + exact reference response): {:.1f} ms, {} ticks\n",
             setup_ms, scenario.num_ticks());
  const rths::ControllerContext context{};
  for (const std::string type : {"pi-p", "smc"}) {
    rths::ControllerSpec spec;
    spec.type = type;
    const auto controller = rths::make_controller(spec, context);
    std::vector<double> ms;
    double checksum = 0.0;
    for (int r = 0; r < repetitions; ++r) {
      rths::SimulationOptions options;
      options.noise_key = {1, static_cast<std::uint64_t>(r)};
      const auto start = clock::now();
      const auto result = rths::simulate(scenario, rths::PlantParameters{}, *controller, options);
      ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - start).count());
      checksum += result.criteria[1];
    }
    std::sort(ms.begin(), ms.end());
    const double median_ms = ms[ms.size() / 2];
    fmt::print("{:<5} {:>7.2f} ms per El Centro run (median of {}, min {:.2f})  {:>6.2f} M ticks/s  "
               "(mean J2 {:.3f} %)\n",
               type, median_ms, repetitions, ms.front(), scenario.num_ticks() / median_ms / 1e3,
               checksum / repetitions);
  }
  return 0;
}
