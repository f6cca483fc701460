// How the cost of a lane-tick depends on the vector width on this machine: the RK4 step of the
// numerical substructure and the transfer system alone (docs/model.md §1–2; no controller, sensor
// noise, logs or criteria; the command is the target x1), for 1, 2, 4 and 8 lanes in the lane
// types of the batched kernel (rths/numerics/lanes.hpp). The program is built three times, for
// the baseline (SSE2), AVX2 and AVX-512 (rths_bench_lane_width, _avx2, _avx512), and prints the
// instruction set it was built for; on a machine without it, it says so and exits. The baseline
// build then runs the other two, so that `rths_bench_lane_width` alone prints every width.
// It answers: does a wider vector make a lane-tick cheaper here? (On the CI machine kind a
// 512-bit operation costs about as much as two 256-bit ones.)
// Usage: rths_bench_lane_width[_avx2|_avx512] [repetitions (default 5)]
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <span>
#include <vector>

#include "rths/model/ground_motion.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/plant/transfer_system.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/numerics/rk4.hpp"
#include "rths/simulation/scenario.hpp"

namespace {

using Clock = std::chrono::steady_clock;

#if defined(__AVX512F__)
constexpr const char* kIsa = "AVX-512";
bool supported() { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"); }
#elif defined(__AVX2__)
constexpr const char* kIsa = "AVX2";
bool supported() { return __builtin_cpu_supports("avx2"); }
#else
constexpr const char* kIsa = "baseline (SSE2)";
bool supported() { return true; }
#endif

/// Seconds for one pass over the scenario with W = LaneCount<L> plants; checksum from the states.
template <class L>
double seconds_per_pass(const rths::Scenario& scenario, std::span<const rths::PlantParameters> plants,
                        double& checksum) {
  using rths::TransferSystem;
  constexpr std::size_t kStates = rths::NumericalSubstructure::kNumStates + TransferSystem::kNumStates;
  const rths::StructureDynamics<L> structure(scenario.structure, plants);
  const rths::BasicTransferSystem<L> plant(plants);
  const double dt = scenario.dt_s;
  const auto n = static_cast<std::size_t>(scenario.num_ticks());
  std::array<L, kStates> y;
  y.fill(L(0.0));
  L f_fb(0.0);
  std::size_t k = 0;
  const auto derivative = [&](rths::Rk4Stage stage, std::span<const L, kStates> ys, std::span<L, kStates> dys) {
    const std::size_t half = 2 * k + (stage.index == 0 ? 0 : (stage.index == 3 ? 2 : 1));
    structure.derivative(ys.template subspan<0, 6>(), scenario.a_g_half_steps_mps2[half], f_fb,
                         dys.template subspan<0, 6>());
    const auto p = ys.template subspan<6, 5>();
    plant.derivative(p, ys[0], plant.a2_N_per_m() * p[TransferSystem::kVelocity], dys.template subspan<6, 5>());
  };
  const auto start = Clock::now();
  for (k = 0; k + 1 < n; ++k) {
    rths::rk4_step<L, kStates>(derivative, dt, std::span<L, kStates>(y));
    f_fb = plant.clipped_force(y[6 + TransferSystem::kForce]);
  }
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  checksum += rths::lane_of(y[0], 0);
  return s;
}

template <class L>
void measure(const rths::Scenario& scenario, int repetitions) {
  constexpr std::size_t W = rths::LaneCount<L>::value;
  std::vector<rths::PlantParameters> plants(W);
  for (std::size_t i = 0; i < W; ++i) plants[i].a3_per_s = 3.0 + 0.1 * static_cast<double>(i);
  std::vector<double> times;
  double checksum = 0.0;
  for (int r = 0; r < repetitions; ++r) times.push_back(seconds_per_pass<L>(scenario, plants, checksum));
  const double best = *std::min_element(times.begin(), times.end());
  const double lane_ticks = static_cast<double>(W) * (scenario.num_ticks() - 1);
  fmt::print("{} lane{}: {:6.2f} ms per pass, {:5.1f} ns per lane-tick, {:6.1f} M lane-ticks/s  (best of {}; "
             "checksum {:.3e})\n",
             W, W > 1 ? "s" : " ", 1e3 * best, 1e9 * best / lane_ticks, lane_ticks / best / 1e6, repetitions, checksum);
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  if (!supported()) {
    fmt::print("built for {}, which this machine does not support\n", kIsa);
    return 0;
  }
  const rths::Scenario scenario =
      rths::Scenario::make(rths::StructureCase::benchmark(1), rths::GroundMotion::benchmark("el-centro"), 0.4);
  fmt::print("structure + transfer system RK4 only, El Centro ({} ticks), built for {}:\n", scenario.num_ticks(), kIsa);
  measure<double>(scenario, repetitions);
  measure<rths::Lanes<2>>(scenario, repetitions);
  measure<rths::Lanes<4>>(scenario, repetitions);
  measure<rths::Lanes<8>>(scenario, repetitions);
#if !defined(__AVX2__)
  // The baseline build runs the builds for AVX2 and AVX-512 beside it, so that one run prints all.
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  for (const char* suffix : {"_avx2", "_avx512"}) {
    const auto other = self.parent_path() / (self.filename().string() + suffix);
    if (!std::filesystem::exists(other)) continue;
    std::fflush(stdout);
    if (std::system(fmt::format("'{}' {}", other.string(), repetitions).c_str()) != 0) return 1;
  }
#endif
  return 0;
}
