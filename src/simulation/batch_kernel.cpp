// The batched kernel: the loop of loop.hpp instantiated with Lanes<kBatchLanes> for the built-in
// controllers, compiled once per instruction set by Highway (foreach_target re-includes this file
// for each target, in its own namespace and with its compiler flags) and dispatched at run time.
// Also the one run's noise, 8 ticks per vector (SensorNoise::at_ticks, for the 1-lane loop).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simulation/batch_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "rths/control/plugin_loader.hpp"
#include "rths/error.hpp"
#include "rths/simulation/batch.hpp"
#include "simulation/laws.hpp"
#include "simulation/loop.hpp"
#include "util/test_hooks.hpp"

#ifndef RTHS_BATCH_KERNEL_TYPES
#define RTHS_BATCH_KERNEL_TYPES
namespace rths {
/// What one batch needs; plants and keys hold kBatchLanes entries.
struct BatchJob {
  const Scenario* scenario;
  const Controller* controller;
  const SimulationOptions* options;
  std::span<const PlantParameters> plants;
  std::span<const NoiseKey> noise_keys;
};

using BatchOutput = std::array<SimulationResult, kBatchLanes>;

/// The batched form of a controller without a fast law (laws.hpp): a plug-in's (checked layout), or
/// a built-in controller that derives from BatchedController (the blocks controller); or null.
inline const BatchedController* batched_interface(const Controller& controller) {
  if (const BatchedController* plugin = plugin_batched_form(controller)) return plugin;
  return dynamic_cast<const BatchedController*>(&controller);
}

}  // namespace rths
#endif

HWY_BEFORE_NAMESPACE();
namespace rths {
namespace HWY_NAMESPACE {

/// Lanes of the loop in this target, its register's width: 8 with AVX-512, 4 with AVX2, 2 with
/// SSE4, SSSE3 and the baseline. A batch of kBatchLanes runs of a built-in controller is simulated
/// as kBatchLanes / kLoopLanes loops of that width, one after the other: GCC compiles a vector type
/// wider than the target's registers into spills to the stack (8 lanes as two AVX2 vectors ran
/// no faster than 8 runs alone). Each lane computes the same bits in any width, so the split
/// changes no result. Also the ticks per vector of SensorNoise::at_ticks. (4 lanes with AVX2 had
/// met a GCC 12 internal compiler error: the loop's arrays of lanes are now LaneArray, and its
/// constructor is inlined into this target's code.)
#if HWY_TARGET <= HWY_AVX3
inline constexpr std::size_t kLoopLanes = 8;
#elif HWY_TARGET <= HWY_AVX2
inline constexpr std::size_t kLoopLanes = 4;
#else
inline constexpr std::size_t kLoopLanes = 2;
#endif
static_assert(kBatchLanes % kLoopLanes == 0 && SensorNoise::kMaxTicksAtOnce % kLoopLanes == 0);
using LoopLanes = Lanes<kLoopLanes>;

#if HWY_TARGET == HWY_SCALAR
/// One lane per vector: Random123's own Philox.
using KernelPhilox = loop::ScalarPhilox;
#else
namespace hn = hwy::HWY_NAMESPACE;

/// Random123's Philox 4×32 (10 rounds) on a vector of lanes at a time, in this target's
/// instructions: the same words as loop::ScalarPhilox (tick_words; test: at_ticks and a batch's
/// runs equal the runs alone). Each 64-bit lane holds one 32-bit word of the counter, so that a
/// round's two 32×32 → 64-bit products are one MulEven each, which every target has; one
/// evaluation gives the words of two ticks (Philox 2×64, before numerics version 3, built each
/// tick's 64×64 → 128-bit product from four).
struct VectorPhilox {
  static constexpr std::uint64_t kMultiplier0 = PHILOX_M4x32_0, kMultiplier1 = PHILOX_M4x32_1;  // Random123's
  static constexpr std::uint64_t kKeyBump0 = PHILOX_W32_0, kKeyBump1 = PHILOX_W32_1;

  /// words0[j][i], words1[j][i] = tick_words(seed[i], stream[i], k0 + j), j < count: W runs in
  /// the lanes, a tick pair per evaluation.
  template <std::size_t W>
  static void generate(const std::uint64_t* seed, const std::uint64_t* stream, std::uint64_t k0, std::size_t count,
                       std::uint64_t (*words0)[W], std::uint64_t (*words1)[W]) {
    const hn::CappedTag<std::uint64_t, W> d;  // W lanes or whole vectors of them
    const std::size_t n = hn::Lanes(d);
    static_assert(W % hn::MaxLanes(d) == 0, "VectorPhilox: whole vectors of lanes");
    const auto low = hn::Set(d, 0xffffffffULL);
    for (std::size_t i = 0; i < W; i += n) {
      const auto seed_i = hn::LoadU(d, seed + i), stream_i = hn::LoadU(d, stream + i);
      const auto key0 = hn::And(seed_i, low), key1 = hn::ShiftRight<32>(seed_i);
      const auto c2 = hn::And(stream_i, low), c3 = hn::ShiftRight<32>(stream_i);
      // Tick k0 + j is word pair (k0 + j) mod 2 of the pair (k0 + j) div 2; counted from the
      // first pair (k0 may be odd, and k0 + count reach 2⁶⁴).
      const std::uint64_t first = k0 >> 1, pairs = count == 0 ? 0 : ((k0 + count - 1) >> 1) - first + 1;
      const std::size_t skip = static_cast<std::size_t>(k0 & 1);
      for (std::uint64_t q = 0; q < pairs; ++q) {
        const std::uint64_t p = first + q;
        auto w0 = hn::Set(d, p & 0xffffffffULL), w1 = hn::Set(d, p >> 32), w2 = c2, w3 = c3;
        rounds(d, key0, key1, w0, w1, w2, w3);
        const std::size_t j = static_cast<std::size_t>(2 * q);  // this pair's even tick is j − skip
        if (j >= skip) {
          hn::StoreU(w0, d, &words0[j - skip][i]);
          hn::StoreU(w1, d, &words1[j - skip][i]);
        }
        if (j + 1 - skip < count) {
          hn::StoreU(w2, d, &words0[j + 1 - skip][i]);
          hn::StoreU(w3, d, &words1[j + 1 - skip][i]);
        }
      }
    }
  }

  /// words0[j], words1[j] = tick_words(seed, stream, k0 + j), j < count (at most
  /// SensorNoise::kMaxTicksAtOnce): one run's consecutive tick pairs, a vector of them at a time.
  static void generate_ticks(std::uint64_t seed, std::uint64_t stream, std::uint64_t k0, std::size_t count,
                             std::uint64_t* words0, std::uint64_t* words1) {
    const hn::CappedTag<std::uint64_t, kLoopLanes> d;
    const std::size_t n = hn::Lanes(d);
    const auto low = hn::Set(d, 0xffffffffULL);
    const auto key0 = hn::Set(d, seed & 0xffffffffULL), key1 = hn::Set(d, seed >> 32);
    const auto c2 = hn::Set(d, stream & 0xffffffffULL), c3 = hn::Set(d, stream >> 32);
    alignas(64) std::uint64_t pair[4][kLoopLanes];
    const std::uint64_t first = k0 >> 1, pairs = count == 0 ? 0 : ((k0 + count - 1) >> 1) - first + 1;
    const std::size_t skip = static_cast<std::size_t>(k0 & 1);
    for (std::uint64_t q0 = 0; q0 < pairs; q0 += n) {
      const auto p = hn::Iota(d, first + q0);  // (wraps past 2⁶⁴ only beyond the last pair)
      auto w0 = hn::And(p, low), w1 = hn::ShiftRight<32>(p), w2 = c2, w3 = c3;
      rounds(d, key0, key1, w0, w1, w2, w3);
      hn::Store(w0, d, pair[0]);
      hn::Store(w1, d, pair[1]);
      hn::Store(w2, d, pair[2]);
      hn::Store(w3, d, pair[3]);
      for (std::size_t l = 0; l < n; ++l) {  // pair first + q0 + l: its ticks j − skip and j + 1 − skip
        const std::size_t j = static_cast<std::size_t>(2 * (q0 + l));
        for (std::size_t half = 0; half < 2; ++half) {
          if (j + half < skip || j + half - skip >= count) continue;
          words0[j + half - skip] = pair[2 * half][l];
          words1[j + half - skip] = pair[2 * half + 1][l];
        }
      }
    }
  }

 private:
  /// Philox 4×32's 10 rounds on the counter (w0, w1, w2, w3), one 32-bit word per 64-bit lane,
  /// with the key (key0, key1): a round is (w0, w1, w2, w3) = (hi1 ^ w1 ^ key0, lo1, hi0 ^ w3 ^
  /// key1, lo0), hi0:lo0 = M0 · w0 and hi1:lo1 = M1 · w2, the key bumped between rounds.
  template <class D, class V>
  static HWY_INLINE void rounds(D d, V key0, V key1, V& w0, V& w1, V& w2, V& w3) {
    const hn::Repartition<std::uint32_t, D> d32;
    const V low = hn::Set(d, 0xffffffffULL);
    const auto m0 = hn::BitCast(d32, hn::Set(d, kMultiplier0)), m1 = hn::BitCast(d32, hn::Set(d, kMultiplier1));
    for (int round = 0; round < 10; ++round) {
      if (round > 0) {
        key0 = hn::And(key0 + hn::Set(d, kKeyBump0), low);
        key1 = hn::And(key1 + hn::Set(d, kKeyBump1), low);
      }
      const V product0 = hn::MulEven(hn::BitCast(d32, w0), m0);
      const V product1 = hn::MulEven(hn::BitCast(d32, w2), m1);
      const V next0 = hn::Xor(hn::Xor(hn::ShiftRight<32>(product1), w1), key0);
      const V next2 = hn::Xor(hn::Xor(hn::ShiftRight<32>(product0), w3), key1);
      w1 = hn::And(product1, low);
      w3 = hn::And(product0, low);
      w0 = next0;
      w2 = next2;
    }
  }
};
using KernelPhilox = VectorPhilox;
#endif

/// A batch through one loop of all its lanes (a plug-in's batched form, whose interface is
/// kBatchLanes wide).
template <class Law>
BatchOutput run_loop(const BatchJob& job, const Law& law) {
  loop::Loop<BatchLanes, Law, KernelPhilox> run(*job.scenario, job.plants, job.noise_keys, law, *job.options);
  return run.run();
}

/// A batch of a built-in controller through kBatchLanes / kLoopLanes loops of this target's width.
template <template <class> class LawOf, class C>
BatchOutput run_loops(const BatchJob& job, const C& controller) {
  const LawOf<LoopLanes> law(controller);
  BatchOutput out;
  for (std::size_t first = 0; first < kBatchLanes; first += kLoopLanes) {
    loop::Loop<LoopLanes, LawOf<LoopLanes>, KernelPhilox> run(*job.scenario, job.plants.subspan(first, kLoopLanes),
                                                              job.noise_keys.subspan(first, kLoopLanes), law,
                                                              *job.options);
    auto lanes = run.run();
    for (std::size_t i = 0; i < kLoopLanes; ++i) out[first + i] = std::move(lanes[i]);
  }
  return out;
}

/// SensorNoise::at_ticks in this target's instructions: kLoopLanes ticks at a time, through the
/// same uniforms_of_words and box_muller as a batch's lanes.
void NoiseOfTicks(std::uint64_t seed, std::uint64_t stream, std::uint64_t k0, std::size_t count, double sigma_x_m,
                  double sigma_f_N, double* x_m, double* f_N) {
  using T = LoopLanes;
  alignas(sizeof(T)) std::uint64_t words0[SensorNoise::kMaxTicksAtOnce], words1[SensorNoise::kMaxTicksAtOnce];
  const std::size_t vectors = (count + kLoopLanes - 1) / kLoopLanes;
  KernelPhilox::generate_ticks(seed, stream, k0, vectors * kLoopLanes, words0, words1);
  for (std::size_t v = 0; v < vectors; ++v) {
    const std::size_t j = v * kLoopLanes;
    // Copied, not load_words<T>: GCC sees a call returning an 8-word vector from this function,
    // compiled for targets without AVX-512, and warns (-Wpsabi) although it is inlined.
    LaneWords<T> w0, w1;
    std::memcpy(&w0, words0 + j, sizeof w0);
    std::memcpy(&w1, words1 + j, sizeof w1);
    T angle, radius;
    uniforms_of_words<T>(w0, w1, angle, radius);
    T x(0.0), f(0.0);
    box_muller(angle, radius, x, f);
    const T noise_x = sigma_x_m * x, noise_f = sigma_f_N * f;
    std::memcpy(x_m + j, &noise_x, sizeof noise_x);
    std::memcpy(f_N + j, &noise_f, sizeof noise_f);
  }
}

/// This target's name: what a dispatch runs (simd_target_in_use asks it).
const char* DispatchedTarget() { return hwy::TargetName(HWY_TARGET); }

void RunBatch(const BatchJob& job, BatchOutput* out) {
  const bool fast = loop::with_fast_law(*job.controller, loop::BuiltInFastLaws{}, [&](auto entry, const auto& c) {
    *out = run_loops<decltype(entry)::template Law>(job, c);
  });
  if (fast) return;
  if (const BatchedController* batched = batched_interface(*job.controller)) {
    *out = run_loop(job, loop::PluginBatchLaw(*job.controller, *batched));
  } else {
    throw std::logic_error("RunBatch: controller '" + job.controller->name() + "' has no batched form");
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace rths
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rths {

HWY_EXPORT(RunBatch);
HWY_EXPORT(NoiseOfTicks);
HWY_EXPORT(DispatchedTarget);

namespace {

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// The compiled targets, best (lowest bit) first.
std::vector<std::int64_t> compiled_targets() {
  std::vector<std::int64_t> out;
  for (std::int64_t t = HWY_TARGETS; t != 0; t &= t - 1) out.push_back(t & -t);
  return out;
}

/// The targets this machine runs and what was wrong with RTHS_SIMD_TARGET (empty when nothing).
struct TargetChoice {
  std::int64_t machine = 0;  ///< compiled targets the machine supports
  std::string error;
};

/// Applies RTHS_SIMD_TARGET once, before the first dispatch (every dispatch of rths calls this
/// first), and remembers what it found. hwy::SupportedTargets() is called here only: Highway
/// 1.0's SupportedTargets() also resets the target every later dispatch calls to the best one
/// the machine has, ignoring DisableTargets, so the pinned target is set again after it
/// (GetChosenTarget().Update), and nothing calls it afterwards. (Until this was found, a
/// pinned run dispatched the best target after any call of simd_target_in_use(): every
/// "pinned" test ran the best one.)
const TargetChoice& target_choice() {
  static const TargetChoice choice = [] {
    TargetChoice c;
    c.machine = hwy::SupportedTargets() & HWY_TARGETS;
    const char* want = std::getenv("RTHS_SIMD_TARGET");
    if (want && *want) {
      const auto targets = compiled_targets();
      std::int64_t keep = 0;
      if (upper(want) == "BASELINE") {
        keep = HWY_STATIC_TARGET;
      } else {
        for (const auto t : targets) {
          if (upper(hwy::TargetName(t)) == upper(want)) keep = t;
        }
      }
      std::string names;
      for (const auto t : targets) names += (names.empty() ? "" : ", ") + std::string(hwy::TargetName(t));
      if (keep == 0) {
        c.error = "RTHS_SIMD_TARGET='" + std::string(want) + "': expected baseline or one of the compiled targets " + names;
      } else if ((c.machine & keep) == 0) {
        c.error = "RTHS_SIMD_TARGET='" + std::string(want) + "': this machine does not support it";
      } else {
        hwy::DisableTargets(HWY_TARGETS & ~keep);
      }
    }
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
    return c;
  }();
  return choice;
}

/// Throws InputError naming the option and the run when options[i] differs from options[0] in
/// anything but the noise key: the kernel applies the first run's options to every lane.
void check_options_agree(std::span<const SimulationOptions> options) {
  const SimulationOptions& a = options[0];
  for (std::size_t i = 1; i < options.size(); ++i) {
    const SimulationOptions& b = options[i];
    const char* differs = nullptr;
    if (b.fidelity != a.fidelity) differs = "fidelity";
    else if (b.tracking_signal != a.tracking_signal) differs = "tracking_signal";
    else if (b.noise.enabled != a.noise.enabled) differs = "noise.enabled";
    else if (b.noise.displacement_level_m2s != a.noise.displacement_level_m2s) differs = "noise.displacement_level_m2s";
    else if (b.noise.force_level_N2s != a.noise.force_level_N2s) differs = "noise.force_level_N2s";
    else if (b.divergence_limit_m != a.divergence_limit_m) differs = "divergence_limit_m";
    else if (b.record_history != a.record_history) differs = "record_history";
    if (differs) {
      throw InputError(std::string("simulate_batch: the runs of a batch must share their options but the noise key; "
                                   "run ") + std::to_string(i) + "'s " + differs + " differs from run 0's");
    }
  }
}

/// Applies RTHS_SIMD_TARGET (target_choice); throws InputError for a bad value.
void choose_target() {
  const TargetChoice& c = target_choice();
  if (!c.error.empty()) throw InputError(c.error);
}

}  // namespace

void SensorNoise::at_ticks(std::uint64_t k0, std::size_t count, double* displacement_m, double* force_N) const {
  if (count > kMaxTicksAtOnce) {
    throw std::invalid_argument("SensorNoise::at_ticks: " + std::to_string(count) + " ticks asked, at most " +
                                std::to_string(kMaxTicksAtOnce));
  }
  if (!enabled_) {
    std::fill(displacement_m, displacement_m + kMaxTicksAtOnce, 0.0);
    std::fill(force_N, force_N + kMaxTicksAtOnce, 0.0);
    return;
  }
  choose_target();
  HWY_DYNAMIC_DISPATCH(NoiseOfTicks)(seed_, stream_, k0, count, sigma_x_m_, sigma_f_N_, displacement_m, force_N);
}

bool has_batched_form(const Controller& controller) {
  return loop::has_fast_law(controller) || batched_interface(controller) != nullptr;
}

std::vector<std::string> simd_targets_compiled() {
  std::vector<std::string> out;
  for (const auto t : compiled_targets()) out.emplace_back(hwy::TargetName(t));
  return out;
}

std::vector<std::string> simd_targets_supported() {
  std::vector<std::string> out;
  for (const auto t : compiled_targets()) {
    if ((target_choice().machine & t) != 0) out.emplace_back(hwy::TargetName(t));
  }
  return out;
}

std::string simd_target_in_use() {
  choose_target();
  return HWY_DYNAMIC_DISPATCH(DispatchedTarget)();  // the dispatch's own answer, not a prediction of it
}

std::vector<SimulationResult> simulate_batch(const Scenario& scenario, std::span<const PlantParameters> plants,
                                             const Controller& controller, std::span<const SimulationOptions> options) {
  if (plants.empty() || plants.size() > kBatchLanes || options.size() != plants.size()) {
    throw std::invalid_argument("simulate_batch: 1 to " + std::to_string(kBatchLanes) +
                                " runs, one option set per plant; got " + std::to_string(plants.size()) +
                                " plants and " + std::to_string(options.size()) + " option sets");
  }
  if (!has_batched_form(controller)) {
    throw InputError("controller '" + controller.name() + "' has no batched form; simulate its runs one at a time");
  }
  check_options_agree(options);
  loop::check_loop_step(controller, scenario);
  const SimulationOptions& shared = options[0];
  loop::check_options(controller, shared);
  if (shared.record_history) throw InputError("simulate_batch keeps no time histories: replay the run with simulate()");
  std::string why;
  // Lanes of invalid plants (and the unused lanes of a short batch) simulate the first valid plant;
  // their results are replaced or dropped.
  std::vector<SimulationResult> results(plants.size());
  std::array<PlantParameters, kBatchLanes> lane_plants;
  std::array<NoiseKey, kBatchLanes> lane_keys;
  std::vector<bool> valid(plants.size());
  std::size_t first_valid = plants.size();
  for (std::size_t i = 0; i < plants.size(); ++i) {
    valid[i] = plants[i].IsValid(&why);
    if (!valid[i]) {
      results[i].status = RunStatus::kError;
      results[i].message = why;
      for (auto& c : results[i].criteria.j) c = std::numeric_limits<double>::quiet_NaN();
    } else if (first_valid == plants.size()) {
      first_valid = i;
    }
  }
  if (first_valid == plants.size()) return results;
  for (std::size_t i = 0; i < kBatchLanes; ++i) {
    const std::size_t from = i < plants.size() && valid[i] ? i : first_valid;
    lane_plants[i] = plants[from];
    lane_keys[i] = options[from].noise_key;
  }
  choose_target();
  if (test_hooks::active()) test_hooks::kernel_fault_point();
  const BatchJob job{&scenario, &controller, &shared, lane_plants, lane_keys};
  BatchOutput lanes;
  HWY_DYNAMIC_DISPATCH(RunBatch)(job, &lanes);
  for (std::size_t i = 0; i < plants.size(); ++i) {
    if (!valid[i]) continue;
    results[i] = std::move(lanes[i]);
  }
  return results;
}

}  // namespace rths
#endif  // HWY_ONCE
