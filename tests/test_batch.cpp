// The batched kernel: each lane of a batch gives bitwise what the run gives alone, for PI-P, SMC,
// AMB, NSMC, ASMC and the example feedforward plug-in (examples/feedforward-plugin), on the four cases and the
// four excitations, perturbed plants, lanes that stop early (diverged) or reach the force limit
// beside lanes that finish, any batch size and lane.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/error.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/simulation.hpp"
#include "simulation/noise_cache.hpp"
#include "child_process.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

/// `seconds` of a benchmark motion on case `c`: the chirp's first, or an earthquake record's from
/// `from_s` (its time shifted to start at 0). The records open with 5 s of zeros: a window within
/// them excites nothing, and every run ends with undefined criteria.
Scenario short_scenario(int c, const std::string& motion, double seconds, double from_s = 5.0) {
  if (motion == "chirp") {  // a faster sweep over the same band
    return Scenario::make(StructureCase::benchmark(c), GroundMotion::chirp({0.5, 40.0, seconds}), 0.4);
  }
  const auto m = GroundMotion::benchmark(motion);
  std::vector<double> t, a;
  for (std::size_t i = 0; i < m.record_time_s().size() && m.record_time_s()[i] <= from_s + seconds; ++i) {
    if (m.record_time_s()[i] < from_s) continue;
    t.push_back(m.record_time_s()[i] - from_s);
    a.push_back(m.record_accel_mps2()[i]);
  }
  return Scenario::make(StructureCase::benchmark(c), GroundMotion::from_record(motion, t, a, "test"), 0.4);
}

/// A built-in controller type, or a plug-in's path.
std::shared_ptr<Controller> controller(const std::string& type, const std::vector<std::pair<std::string, double>>& p = {}) {
  ControllerSpec spec;
  if (type.ends_with(".so")) {
    spec.plugin = type;
  } else {
    spec.type = type;
  }
  for (const auto& [k, v] : p) spec.parameters.set(k, v, "test");
  return make_controller(spec, ControllerContext{});
}

/// Eight plants: nominal, perturbed ones, and two with a lower force limit (lane 3: one that
/// PI-P's El Centro run just reaches; lane 6: one far below its peak, so that the run grows until
/// it diverges).
std::vector<PlantParameters> plants(double force_limit_3_N = 5400.0, double force_limit_6_N = 4000.0) {
  std::vector<PlantParameters> out(kBatchLanes);
  const double a3[] = {3.3, 1.8, 4.9, 3.0, 2.4, 3.9, 3.3, 5.5};
  const double ke[] = {1.19e6, 1.25e6, 1.12e6, 1.3e6, 1.16e6, 1.21e6, 1.19e6, 1.08e6};
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].a3_per_s = a3[i];
    out[i].specimen_stiffness_N_per_m = ke[i];
    out[i].beta1_per_s = 425.0 + 3.0 * static_cast<double>(i);
  }
  out[3].force_limit_N = force_limit_3_N;
  out[6].force_limit_N = force_limit_6_N;
  return out;
}

using rths::test::same_bits;

void require_equal(const SimulationResult& batched, const SimulationResult& alone) {
  CHECK(batched.status == alone.status);
  CHECK(batched.message == alone.message);
  CHECK(batched.ticks == alone.ticks);
  CHECK(same_bits(batched.stop_time_s, alone.stop_time_s));
  CHECK(batched.force_saturated == alone.force_saturated);
  CHECK(same_bits(batched.peak_force_N, alone.peak_force_N));
  CHECK(same_bits(batched.force_margin, alone.force_margin));
  CHECK(same_bits(batched.peak_command_m, alone.peak_command_m));
  CHECK(same_bits(batched.command_margin, alone.command_margin));
  for (int j = 0; j < kNumCriteria; ++j) {
    INFO("J" << j + 1 << ": " << batched.criteria[j] << " vs " << alone.criteria[j]);
    CHECK(same_bits(batched.criteria[j], alone.criteria[j]));
  }
}

/// Runs the plants as one batch and one by one; returns the statuses seen.
std::vector<RunStatus> compare(const Scenario& s, const Controller& c, const std::vector<PlantParameters>& ps,
                               SimulationOptions o) {
  std::vector<SimulationOptions> options(ps.size(), o);
  for (std::size_t i = 0; i < ps.size(); ++i) options[i].noise_key = {17, 1000 + i};
  const auto batched = simulate_batch(s, ps, c, options);
  REQUIRE(batched.size() == ps.size());
  std::vector<RunStatus> statuses;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    INFO("lane " << i);
    require_equal(batched[i], simulate(s, ps[i], c, options[i]));
    statuses.push_back(batched[i].status);
  }
  // Criteria were compared, not only errors (a motion that excites nothing leaves them undefined).
  const auto finished = std::count_if(batched.begin(), batched.end(), [](const SimulationResult& r) {
    return r.status == RunStatus::kOk || r.status == RunStatus::kForceLimit;
  });
  CHECK(finished >= 1);
  return statuses;
}

/// The excitations and cases the batch-equals-alone tests run. The sanitizer build checks memory,
/// not bits (the optimized build checks those on every instruction set): two cases and two
/// excitations there, the record and the chirp.
std::vector<std::string> checked_motions() {
  if (test::kSanitized) return {"el-centro", "chirp"};
  return {"el-centro", "kobe", "morgan-hill", "chirp"};
}
constexpr int kCheckedCases = test::kSanitized ? 2 : 4;

}  // namespace

TEST_CASE("a batch of PI-P or SMC runs equals the runs alone, bit for bit, on every case and excitation") {
  const auto pip = controller("pi-p");
  const auto smc = controller("smc");
  const auto smc_estimator = controller("smc", {{"kalman_q", 1e3}});
  const auto ps = plants();
  for (const std::string& motion : checked_motions()) {
    for (int c = 1; c <= kCheckedCases; ++c) {
      INFO(motion << ", case " << c);
      const Scenario s = short_scenario(c, motion, 2.5);
      SimulationOptions o;
      compare(s, *pip, ps, o);
      compare(s, *smc, ps, o);
      o.fidelity = Fidelity::kSimulink;
      o.tracking_signal = TrackingSignal::kEstimate;
      compare(s, *smc_estimator, ps, o);
    }
  }
  CHECK(has_batched_form(*pip));
  CHECK(has_batched_form(*smc));
}

TEST_CASE("a batch of AMB, NSMC or ASMC runs equals the runs alone, bit for bit, on every case and excitation") {
  const auto amb = controller("amb");
  const auto nsmc = controller("nsmc");
  const auto nsmc_estimator = controller("nsmc", {{"kalman_q", 1e3}});
  const auto asmc = controller("asmc");
  const auto ps = plants();
  for (const std::string& motion : checked_motions()) {
    for (int c = 1; c <= kCheckedCases; ++c) {
      INFO(motion << ", case " << c);
      const Scenario s = short_scenario(c, motion, 2.5);
      SimulationOptions o;
      compare(s, *amb, ps, o);
      compare(s, *asmc, ps, o);
      compare(s, *nsmc, ps, o);
      o.fidelity = Fidelity::kSimulink;
      o.tracking_signal = TrackingSignal::kEstimate;
      compare(s, *nsmc_estimator, ps, o);
      compare(s, *asmc, ps, o);
    }
  }
  CHECK(has_batched_form(*amb));
  CHECK(has_batched_form(*nsmc));
  CHECK(has_batched_form(*asmc));
}

// The plug-in's batched form is its own code, the same whichever target rths dispatches: this
// test is not among those rerun under every target below.
TEST_CASE("the example plug-in's batched form equals its runs alone, bit for bit, on every case and excitation") {
  const auto feedforward = controller(RTHS_PLUGIN_FEEDFORWARD);  // examples/feedforward-plugin
  REQUIRE(has_batched_form(*feedforward));  // so that the comparisons run its batched form
  const auto ps = plants();
  for (const std::string motion : {"el-centro", "kobe", "morgan-hill", "chirp"}) {
    for (int c = 1; c <= 4; ++c) {
      INFO(motion << ", case " << c);
      compare(short_scenario(c, motion, 2.5), *feedforward, ps, SimulationOptions{});
    }
  }
}

TEST_CASE("lanes that diverge or reach the force limit keep their own result beside lanes that finish") {
  const Scenario s = short_scenario(1, "el-centro", 8.0, 0.0);  // 3 s of shaking
  // Each controller's force limits for lanes 3 and 6 (SMC and the feedforward plug-in need less
  // force than PI-P, and diverge only further below their peak).
  const std::vector<std::tuple<std::string, double, double>> limits = {
      {"pi-p", 5400.0, 4000.0}, {"smc", 4000.0, 1000.0}, {RTHS_PLUGIN_FEEDFORWARD, 4000.0, 2000.0}};
  for (const auto& [type, limit_3_N, limit_6_N] : limits) {
    INFO(type);
    const auto c = controller(type);
    SimulationOptions o;
    o.divergence_limit_m = 0.01;  // the weaker plants run past it at different times: "diverged"
    const auto statuses = compare(s, *c, plants(limit_3_N, limit_6_N), o);
    auto count = [&](RunStatus st) { return std::count(statuses.begin(), statuses.end(), st); };
    INFO("ok " << count(RunStatus::kOk) << ", force limit " << count(RunStatus::kForceLimit) << ", diverged "
               << count(RunStatus::kDiverged));
    // One batch holds lanes that finish ok, one that reaches the force limit and one that stops early.
    CHECK(count(RunStatus::kDiverged) >= 1);
    CHECK(count(RunStatus::kForceLimit) >= 1);
    CHECK(count(RunStatus::kOk) >= 1);
    // Without the tight divergence limit, the low force limit is reached in its lane alone.
    const auto loose = compare(s, *c, plants(limit_3_N, limit_6_N), SimulationOptions{});
    CHECK(loose[3] == RunStatus::kForceLimit);
    CHECK(loose[6] == RunStatus::kForceLimit);
    CHECK(std::count(loose.begin(), loose.end(), RunStatus::kOk) >= 1);
  }
}

TEST_CASE("a run's result does not depend on its lane, the batch size or the other lanes") {
  const auto smc = controller("smc");
  const Scenario s = short_scenario(2, "el-centro", 2.0);
  const auto ps = plants();
  SimulationOptions o;
  o.noise_key = {5, 77};
  const auto alone = simulate(s, ps[3], *smc, o);
  for (std::size_t size : {std::size_t{1}, std::size_t{3}, kBatchLanes}) {
    for (std::size_t lane = 0; lane < size; ++lane) {
      INFO("batch of " << size << ", lane " << lane);
      std::vector<PlantParameters> batch(size, ps[(lane + 1) % ps.size()]);
      std::vector<SimulationOptions> options(size, o);
      for (std::size_t i = 0; i < size; ++i) options[i].noise_key = {5, 900 + i};
      batch[lane] = ps[3];
      options[lane].noise_key = {5, 77};
      require_equal(simulate_batch(s, batch, *smc, options)[lane], alone);
    }
  }
}

TEST_CASE("a batch that reads the noise an earlier batch of its plants generated gives the bits of one that generates it") {
  // A NoiseCache lent to the thread (src/simulation/noise_cache.hpp) keeps a batch's sensor noise
  // for the next batch of the same noise keys and levels: here SMC's batches after PI-P's, as a
  // campaign's tasks run them. Each is compared with the same batch on another thread, which has
  // no cache and generates its noise.
  loop::NoiseCachePool pool;
  const loop::NoiseCacheLease lease(pool);
  const auto pip = controller("pi-p");
  const auto smc = controller("smc");
  const Scenario s = short_scenario(1, "el-centro", 3.0);
  const auto ps = plants();
  auto keyed = [&](std::uint64_t first_stream) {
    std::vector<SimulationOptions> options(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) options[i].noise_key = {23, first_stream + i};
    return options;
  };
  auto without_cache = [&](const Controller& c, const std::vector<SimulationOptions>& options) {
    std::vector<SimulationResult> out;
    std::thread([&] { out = simulate_batch(s, ps, c, options); }).join();
    return out;
  };
  auto require_batches_equal = [](const std::vector<SimulationResult>& warm, const std::vector<SimulationResult>& cold) {
    REQUIRE(warm.size() == cold.size());
    for (std::size_t i = 0; i < warm.size(); ++i) {
      INFO("lane " << i);
      require_equal(warm[i], cold[i]);
    }
    REQUIRE(cold[0].status == RunStatus::kOk);  // criteria compared, not only errors
  };
  SECTION("after a whole record of the same plants") {
    const auto options = keyed(500);
    const auto cold = without_cache(*smc, options);
    simulate_batch(s, ps, *pip, options);
    require_batches_equal(simulate_batch(s, ps, *smc, options), cold);
    require_batches_equal(simulate_batch(s, ps, *smc, options), cold);  // and again, from the same slot
  }
  SECTION("after a batch whose every lane stopped early: the noise held for its first ticks only") {
    const auto options = keyed(600);
    const auto cold = without_cache(*smc, options);
    auto stopping = options;
    for (auto& o : stopping) o.divergence_limit_m = 1e-5;
    const auto stopped = simulate_batch(s, ps, *pip, stopping);
    for (const auto& r : stopped) {
      INFO("status " << static_cast<int>(r.status) << ", ticks " << r.ticks);
      CHECK(r.status == RunStatus::kDiverged);
      CHECK(r.ticks > 64);  // more than one block of noise held
      CHECK(r.ticks < s.num_ticks());
    }
    require_batches_equal(simulate_batch(s, ps, *smc, options), cold);
  }
  SECTION("after the same plants with another noise level: not that noise") {
    const auto options = keyed(700);
    auto louder = options;
    for (auto& o : louder) o.noise.displacement_level_m2s *= 4.0;
    const auto cold = without_cache(*smc, louder);
    simulate_batch(s, ps, *pip, options);
    const auto warm = simulate_batch(s, ps, *smc, louder);
    require_batches_equal(warm, cold);
    CHECK(warm[0].criteria[1] != without_cache(*smc, options)[0].criteria[1]);  // the level matters
  }
}

TEST_CASE("an invalid plant in a batch is that run's error, and the other lanes run") {
  const auto pip = controller("pi-p");
  const Scenario s = short_scenario(1, "el-centro", 1.0);
  auto ps = plants();
  ps.resize(3);
  ps[1].specimen_stiffness_N_per_m = -1.0;
  std::vector<SimulationOptions> options(3);
  const auto r = simulate_batch(s, ps, *pip, options);
  CHECK(r[1].status == RunStatus::kError);
  CHECK_THAT(r[1].message, Catch::Contains("specimen_stiffness_N_per_m"));
  require_equal(r[0], simulate(s, ps[0], *pip, options[0]));
  require_equal(r[2], simulate(s, ps[2], *pip, options[2]));
  CHECK_THROWS_AS(simulate(s, ps[1], *pip, options[1]), InputError);
}

TEST_CASE("the kernel names the instruction sets it was compiled for and the one in use") {
  const auto compiled = simd_targets_compiled();
  REQUIRE_FALSE(compiled.empty());
  const std::string used = simd_target_in_use();
  CHECK(std::find(compiled.begin(), compiled.end(), used) != compiled.end());
}

TEST_CASE("the bitwise tests hold with every instruction set this machine can dispatch") {
  // This process dispatches the best target; the bit-for-bit tests (batch vs alone, the 1-lane
  // noise vs the scalar reference, broadcasts, exact divisors) run again in a child process
  // pinned to each other target this machine supports, and to the baseline.
  const std::vector<std::string> tests = {
      "a batch of PI-P or SMC runs equals the runs alone, bit for bit, on every case and excitation",
      "a batch of AMB, NSMC or ASMC runs equals the runs alone, bit for bit, on every case and excitation",
      "lanes that diverge or reach the force limit keep their own result beside lanes that finish",
      "a run's result does not depend on its lane, the batch size or the other lanes",
      "a batch that reads the noise an earlier batch of its plants generated gives the bits of one that generates it",
      "SensorNoise::at_ticks gives at_tick's bits, for any start and count",
      "ExactDivisor multiplies by a power of two's reciprocal with the division's bits, and divides otherwise"};
  std::string names;
  for (const auto& t : tests) {  // Catch's test spec: names separated by ',' (a comma in a name escaped)
    if (!names.empty()) names += ',';
    for (const char c : t) names += c == ',' ? std::string("\\,") : std::string(1, c);
  }
  auto targets = simd_targets_supported();
  REQUIRE_FALSE(targets.empty());
  targets.erase(targets.begin());  // the one this process uses
  // The sanitizer build (4-8x slower) checks the baseline only, the target most unlike the
  // default (scalar code, Random123's own Philox); the optimized build checks them all.
  if (test::kSanitized) targets.clear();
  targets.emplace_back("baseline");
  test::TempDir dir;
  for (const auto& target : targets) {
    const auto err = dir.path() / ("stderr-" + target + ".txt");
    const int code = test::wait_exit(test::spawn_program(
        "/proc/self/exe", {names, "--warn", "NoTests"}, {"RTHS_SIMD_TARGET=" + target}, RLIM_INFINITY, err));
    INFO("RTHS_SIMD_TARGET=" << target << ": " << test::slurp(err));
    CHECK(code == 0);
  }
}
