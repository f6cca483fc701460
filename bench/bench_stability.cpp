// What the linear stability analysis costs per plant, on one core: PI-P (exact map, 16 states)
// and SMC (finite differences about its rest, 19 states), case 4, plants perturbed around the
// benchmark's nominal values; stability_margin alone, then with delay_margin_ms too. Prints
// plants/s for each and the share of an El Centro run that one analysis is: of a single run, and
// of a run in a batch of 8 (simulate_batch; a campaign then analyses each of its plants), timed
// in turn with the same 8 plants' analyses, five rounds, the medians.
//
//   build/rths_bench_stability [plants]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fmt/core.h>
#include <vector>

#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/stability/linearised_loop.hpp"
#include "rths/stability/stability_margins.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<rths::PlantParameters> plants(int n) {
  std::vector<rths::PlantParameters> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {  // a deterministic spread over ±2 standard deviations
    const double u = 2.0 * (static_cast<double>((i * 7919) % 1000) / 999.0) - 1.0;
    const double v = 2.0 * (static_cast<double>((i * 104729) % 997) / 996.0) - 1.0;
    out[static_cast<std::size_t>(i)].specimen_stiffness_N_per_m = 1.19e6 + 2.0 * 5e4 * u;
    out[static_cast<std::size_t>(i)].beta2_per_s2 = 9.9976e4 + 2.0 * 3.3e3 * v;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rths;
  const int n = argc > 1 ? std::atoi(argv[1]) : 2000;
  const auto structure = StructureCase::benchmark(4);
  const PiPController pip(ControllerContext{kDt_s, {}}, PiPController::Options{});
  const SmcController smc(ControllerContext{kDt_s, {}}, SmcController::Options{});
  const auto scenario = Scenario::make(structure, GroundMotion::benchmark("el-centro"), 0.4);
  const auto ps = plants(n);
  fmt::print("{} plants per measurement, case 4, one thread\n", n);
  fmt::print("{:>10} {:>22} {:>22} {:>14} {:>16}\n", "controller", "margin only (plants/s)",
             "with delay (plants/s)", "El Centro run", "analysis / run");
  for (const Controller* c : {static_cast<const Controller*>(&pip), static_cast<const Controller*>(&smc)}) {
    double rates[2] = {0.0, 0.0}, per_plant_s[2] = {0.0, 0.0}, checksum = 0.0;
    for (int with_delay = 0; with_delay < 2; ++with_delay) {
      StabilityOptions o;
      o.delay_margin = with_delay == 1;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& p : ps) {
        const auto m = stability_margins(linearise_loop(structure, kDt_s, p, *c), o);
        checksum += m.stability_margin_per_s + (with_delay ? m.delay_margin_ms : 0.0);
      }
      const double s = seconds_since(t0);
      rates[with_delay] = n / s;
      per_plant_s[with_delay] = s / n;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = simulate(scenario, PlantParameters{}, *c, SimulationOptions{});
    const double run_s = seconds_since(t0);
    fmt::print("{:>10} {:>22.0f} {:>22.0f} {:>12.1f} ms {:>15.2f}%   (checksum {:.6g}, run {})\n", c->name(), rates[0],
               rates[1], run_s * 1e3, 100.0 * per_plant_s[1] / run_s, checksum, to_string(r.status));
  }
  // In a batch: the runs against their analyses, interleaved.
  fmt::print("\n{:>10} {:>24} {:>24} {:>22}\n", "controller", "batch of 8 runs (ms)", "8 analyses (ms)",
             "analysis / batched run");
  const std::vector<PlantParameters> eight(ps.begin(), ps.begin() + std::min<std::ptrdiff_t>(8, n));
  const std::vector<SimulationOptions> options(eight.size());
  for (const Controller* c : {static_cast<const Controller*>(&pip), static_cast<const Controller*>(&smc)}) {
    std::vector<double> batch_ms, analysis_ms;  // the runs alone; their 8 analyses
    double checksum = 0.0;
    for (int round = 0; round < 5; ++round) {
      auto t0 = std::chrono::steady_clock::now();
      const auto results = simulate_batch(scenario, eight, *c, options);
      batch_ms.push_back(seconds_since(t0) * 1e3);
      t0 = std::chrono::steady_clock::now();
      for (const auto& p : eight) checksum += stability_margins(linearise_loop(structure, kDt_s, p, *c)).delay_margin_ms;
      analysis_ms.push_back(seconds_since(t0) * 1e3);
      checksum += results.front().criteria.j[3];
    }
    std::sort(batch_ms.begin(), batch_ms.end());
    std::sort(analysis_ms.begin(), analysis_ms.end());
    const double b = batch_ms[2], a = analysis_ms[2];
    fmt::print("{:>10} {:>24.2f} {:>24.3f} {:>21.2f}%   (checksum {:.6g})\n", c->name(), b, a, 100.0 * a / b,
               checksum);
  }
  return 0;
}
