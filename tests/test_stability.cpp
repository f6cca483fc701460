// The linearised loop and its stability margins (docs/model.md §13): the map against an
// independent composition, finite differences against superposition, and the margins' predictions
// against the simulation itself.
#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <vector>

#include <Eigen/Eigenvalues>

#include "rths/control/block_diagram.hpp"
#include "rths/control/blocks_controller.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/plugin_loader.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/simulation/scenario.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/stability/linearised_loop.hpp"
#include "rths/stability/stability_margins.hpp"
#include "rths/study/failure_event.hpp"
#include "rths/study/study.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

PiPController pi_p(double kp = 2.0, double ki = 95.0) {
  PiPController::Options o;
  o.kp = kp;
  o.ki_per_s = ki;
  return PiPController(ControllerContext{kDt_s, {}}, o);
}

/// 0, 1, ..., n − 1.
std::vector<int> ticks_below(int n) {
  std::vector<int> out(static_cast<std::size_t>(std::max(n, 0)));
  std::iota(out.begin(), out.end(), 0);
  return out;
}

}  // namespace

TEST_CASE("stability: PI-P's map by finite differences equals its exact map", "[stability]") {
  const auto c = pi_p();
  const PlantParameters plant;
  for (int number : {1, 4}) {
    const auto structure = StructureCase::benchmark(number);
    LinearisationOptions exact, fd;
    exact.method = LinearisationMethod::kSuperposition;
    fd.method = LinearisationMethod::kFiniteDifference;
    const auto a = linearise_loop(structure, kDt_s, plant, c, exact);
    const auto b = linearise_loop(structure, kDt_s, plant, c, fd);
    CHECK(a.exact);
    CHECK_FALSE(b.exact);
    CHECK(a.held_command);
    CHECK(a.num_states() == 16);
    CHECK(relative_difference(a.closed, b.closed) < 1e-9);
    CHECK(relative_difference(a.B, b.B) < 1e-9);
    CHECK(b.non_smooth_states.empty());
    const auto m = stability_margins(a);
    INFO("case " << number << ": sigma " << m.stability_margin_per_s << " 1/s, delay margin " << m.delay_margin_ms);
    CHECK(m.stability_margin_per_s > 0.0);
    const int d = static_cast<int>(std::floor(m.delay_margin_ms * 1e-3 / kDt_s));
    CHECK(spectral_radius_with_delay(a, d) < 1.0);
    CHECK(spectral_radius_with_delay(a, d + 1) > 1.0);
  }
}

TEST_CASE("stability: SMC's map and margins", "[stability]") {
  const SmcController smc(ControllerContext{kDt_s, {}}, SmcController::Options{});
  const PlantParameters plant;
  const auto structure = StructureCase::benchmark(1);
  const auto a = linearise_loop(structure, kDt_s, plant, smc);
  CHECK_FALSE(a.exact);
  CHECK_FALSE(a.held_command);
  // Its rest: the boundary layer at Φ = η/λ, every other state 0.
  const auto phi = std::find(a.state_names.begin(), a.state_names.end(), "controller.xc[5]") - a.state_names.begin();
  CHECK(a.rest_state(phi) == Approx(0.1 / 188.0).epsilon(1e-9));
  CHECK(a.rest_state.cwiseAbs().sum() == Approx(0.1 / 188.0).epsilon(1e-9));
  // Not smooth at rest: Φ' has |x1d| and |x2d| (the lead filters of x_d, v_d and their inputs).
  const auto& kinks = a.non_smooth_states;
  for (const char* s : {"x1", "v1", "controller.xc[0]", "controller.xc[1]"}) {
    CHECK(std::find(kinks.begin(), kinks.end(), s) != kinks.end());
  }
  CHECK(kinks.size() == 4);
  const auto m = stability_margins(a);
  CHECK(m.stability_margin_per_s > 0.0);
  const int d = static_cast<int>(std::floor(m.delay_margin_ms * 1e-3 / kDt_s));
  CHECK(spectral_radius_with_delay(a, d) < 1.0);
  CHECK(spectral_radius_with_delay(a, d + 1) > 1.0);
}

TEST_CASE("stability: the delay margin against the simulation with command_delay_ms", "[stability]") {
  // PI-P and SMC, nominal plant, case 1, El Centro: one tick less than the margin finishes ok,
  // one tick more reaches the force limit or diverges (the mode at the delay margin grows).
  const auto pip = pi_p();
  const SmcController smc(ControllerContext{kDt_s, {}}, SmcController::Options{});
  const auto structure = StructureCase::benchmark(1);
  const auto scenario = Scenario::make(structure, GroundMotion::benchmark("el-centro"), 0.4);
  for (const Controller* c : {static_cast<const Controller*>(&pip), static_cast<const Controller*>(&smc)}) {
    PlantParameters plant;
    const auto loop = linearise_loop(structure, kDt_s, plant, *c);
    const auto m = stability_margins(loop);
    const double ticks = m.delay_margin_ms * 1e-3 / kDt_s;
    INFO(c->name() << ": delay margin " << m.delay_margin_ms << " ms = " << ticks << " ticks");
    REQUIRE(std::isfinite(ticks));
    const int below = static_cast<int>(std::floor(ticks)), above = below + 1;
    CHECK(spectral_radius_with_delay(loop, below) < 1.0);
    CHECK(spectral_radius_with_delay(loop, above) > 1.0);
    plant.command_delay_ms = below * kDt_s * 1e3;
    REQUIRE(plant.command_delay_ticks(kDt_s) == below);
    CHECK(simulate(scenario, plant, *c, SimulationOptions{}).status == RunStatus::kOk);
    plant.command_delay_ms = above * kDt_s * 1e3;
    const auto status = simulate(scenario, plant, *c, SimulationOptions{}).status;
    CHECK((status == RunStatus::kForceLimit || status == RunStatus::kDiverged));
  }
}

TEST_CASE("stability: a blocks controller and a linear plug-in, differences against superposition", "[stability]") {
  const Study study = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / "pi-p-as-blocks.toml");
  const Campaign campaign(study);
  const Controller& blocks = campaign.controller(1);
  REQUIRE(blocks.name() == "blocks");
  const auto plugin = load_plugin_controller(RTHS_PLUGIN_FEEDFORWARD, ControllerContext{kDt_s, {}}, ControllerParameters{});
  PlantParameters plant;
  plant.specimen_stiffness_N_per_m = 1.3e6;
  plant.a3_per_s = 1.0;
  LinearisationOptions exact, fd;
  exact.method = LinearisationMethod::kSuperposition;
  fd.method = LinearisationMethod::kFiniteDifference;
  for (const Controller* c : {&blocks, static_cast<const Controller*>(plugin.get())}) {
    INFO(c->name());
    const auto structure = StructureCase::benchmark(3);
    const auto a = linearise_loop(structure, kDt_s, plant, *c, exact);
    const auto b = linearise_loop(structure, kDt_s, plant, *c, fd);
    CHECK(relative_difference(a.closed, b.closed) < 1e-9);
    CHECK(relative_difference(a.A, b.A) < 1e-9);
    CHECK(relative_difference(a.B, b.B) < 1e-9);
    CHECK(b.non_smooth_states.empty());
  }
  // The blocks form of PI-P is PI-P: the same map (its states in the blocks' order) and margins.
  const auto pip = linearise_loop(StructureCase::benchmark(3), kDt_s, plant, pi_p());
  const auto blk = linearise_loop(StructureCase::benchmark(3), kDt_s, plant, blocks);
  const auto mp = stability_margins(pip), mb = stability_margins(blk);
  CHECK(mb.stability_margin_per_s == Approx(mp.stability_margin_per_s).epsilon(1e-9));
  CHECK(mb.delay_margin_ms == Approx(mp.delay_margin_ms).epsilon(1e-9));
}

TEST_CASE("stability: a batch with different command delays per lane equals the runs alone, bit for bit", "[stability]") {
  const auto pip = pi_p();
  const SmcController smc(ControllerContext{kDt_s, {}}, SmcController::Options{});
  const auto structure = StructureCase::benchmark(2);
  // The first 12 s of El Centro (its shaking starts after 5 s of zeros).
  const auto full = GroundMotion::benchmark("el-centro");
  std::vector<double> t, a;
  for (std::size_t i = 0; i < full.record_time_s().size() && full.record_time_s()[i] <= 12.0; ++i) {
    t.push_back(full.record_time_s()[i]);
    a.push_back(full.record_accel_mps2()[i]);
  }
  const auto scenario = Scenario::make(structure, GroundMotion::from_record("el-centro-12s", t, a, "test"), 0.4);
  std::vector<PlantParameters> plants(8);
  std::vector<SimulationOptions> options(8);
  for (std::size_t i = 0; i < plants.size(); ++i) {
    plants[i].command_delay_ms = static_cast<double>(i % 4) * 1.5;  // 0, 1.5, 3, 4.5 ms: 0, 6, 12, 18 ticks
    plants[i].specimen_stiffness_N_per_m = 1.19e6 + 1e4 * static_cast<double>(i);
    options[i].noise_key = NoiseKey{7, i};
  }
  for (const Controller* c : {static_cast<const Controller*>(&pip), static_cast<const Controller*>(&smc)}) {
    const auto batch = simulate_batch(scenario, plants, *c, options);
    for (std::size_t i = 0; i < plants.size(); ++i) {
      INFO(c->name() << " lane " << i);
      const auto alone = simulate(scenario, plants[i], *c, options[i]);
      CHECK(batch[i].status == alone.status);
      CHECK(batch[i].ticks == alone.ticks);
      for (std::size_t j = 0; j < alone.criteria.j.size(); ++j) {
        CHECK(std::bit_cast<std::uint64_t>(batch[i].criteria.j[j]) == std::bit_cast<std::uint64_t>(alone.criteria.j[j]));
      }
    }
    // The delay changes the runs (the lanes with 0 and 18 ticks differ in J4).
    CHECK(batch[0].criteria.j[3] != batch[3].criteria.j[3]);
  }
}

TEST_CASE("stability: the delay margin is the first whole-tick delay the augmented map finds unstable", "[stability]") {
  // Every built-in controller, every case, plants spread over the benchmark's distributions: the
  // loop with d whole ticks of delay (its delay line's states in the map) is stable for every
  // d < delay_margin and unstable for the first d above it, so no crossing of any eigenvalue
  // branch was missed. And a base grid of 16 points (cells wide enough to hold two crossings)
  // finds the margins of one of 1024 points, to 1e-7 (the crossing's refinement: AMB's 35 states give
  // 1e-8): the cells' refinement sees what a fine grid sees.
  std::vector<std::shared_ptr<const Controller>> controllers;
  for (const char* type : {"pi-p", "smc", "amb", "nsmc", "asmc"}) {
    ControllerSpec spec;
    spec.type = type;
    controllers.push_back(make_controller(spec, ControllerContext{}));
  }
  StabilityOptions coarse, fine;
  coarse.sweep_points = 16;
  fine.sweep_points = 1024;
  int checked = 0;
  const int plants = test::kSanitized ? 2 : 8;  // the sanitizer build: cases 1 and 2, the same code
  for (int i = 0; i < plants; ++i) {
    PlantParameters plant;
    plant.a3_per_s = 3.3 + 1.3 * std::sin(1.7 * i);
    plant.beta2_per_s2 = 9.9976e4 + 6e3 * std::cos(2.3 * i);
    plant.specimen_stiffness_N_per_m = 1.19e6 + 1e5 * std::sin(0.9 * i + 1.0);
    const auto structure = StructureCase::benchmark(1 + i % 4);
    for (const auto& c : controllers) {
      const auto loop = linearise_loop(structure, kDt_s, plant, *c);
      const auto m = stability_margins(loop);
      INFO(c->name() << " plant " << i << " case " << 1 + i % 4 << ": sigma " << m.stability_margin_per_s << ", margin "
                     << m.delay_margin_ms);
      if (!(m.stability_margin_per_s > 0.0)) {
        CHECK(m.delay_margin_ms == 0.0);
        continue;
      }
      REQUIRE(std::isfinite(m.delay_margin_ms));
      const int first_unstable = static_cast<int>(std::floor(m.delay_margin_ms * 1e-3 / kDt_s)) + 1;
      // The sanitizer build: no added delay, half the margin and the last stable tick (the same code).
      const std::vector<int> stable_delays =
          test::kSanitized ? std::vector<int>{0, first_unstable / 2, first_unstable - 1} : ticks_below(first_unstable);
      for (int d : stable_delays) CHECK(spectral_radius_with_delay(loop, d) < 1.0);
      CHECK(spectral_radius_with_delay(loop, first_unstable) >= 1.0);
      if (!test::kSanitized) {
        CHECK(stability_margins(loop, coarse).delay_margin_ms == Approx(m.delay_margin_ms).epsilon(1e-7));
        CHECK(stability_margins(loop, fine).delay_margin_ms == Approx(m.delay_margin_ms).epsilon(1e-7));
      }
      ++checked;
    }
  }
  CHECK(checked >= (test::kSanitized ? 8 : 32));
}

TEST_CASE("stability: a plant's own command delay is in its loop, and its delay margin is what is left", "[stability]") {
  const auto pip = pi_p();
  const SmcController smc(ControllerContext{kDt_s, {}}, SmcController::Options{});
  const auto structure = StructureCase::benchmark(1);
  const auto scenario = Scenario::make(structure, GroundMotion::benchmark("el-centro"), 0.4);
  for (const Controller* c : {static_cast<const Controller*>(&pip), static_cast<const Controller*>(&smc)}) {
    INFO(c->name());
    PlantParameters plant;
    const auto m0 = stability_margins(linearise_loop(structure, kDt_s, plant, *c));
    const int margin_ticks = static_cast<int>(std::floor(m0.delay_margin_ms * 1e-3 / kDt_s));
    for (int d : {3, margin_ticks, margin_ticks + 1}) {
      INFO("own delay " << d << " ticks, margin without it " << m0.delay_margin_ms << " ms");
      plant.command_delay_ms = d * kDt_s * 1e3;
      const auto loop = linearise_loop(structure, kDt_s, plant, *c);
      CHECK(loop.delay_ticks == d);
      CHECK(loop.closed.rows() == loop.A.rows() + d * (loop.held_command ? 1 : 4));
      const auto m = stability_margins(loop);
      auto run = simulate(scenario, plant, *c, SimulationOptions{});
      record_stability_margins(structure, kDt_s, plant, *c, Fidelity::kExact, run);
      CHECK(run.stability_margin_per_s == m.stability_margin_per_s);
      CHECK(run.delay_margin_ms == m.delay_margin_ms);
      if (d <= margin_ticks) {
        CHECK(m.stability_margin_per_s > 0.0);
        CHECK(m.delay_margin_ms == Approx(m0.delay_margin_ms - d * kDt_s * 1e3).epsilon(1e-9));
        CHECK(run.status == RunStatus::kOk);
      } else {
        CHECK(m.stability_margin_per_s < 0.0);
        CHECK(m.delay_margin_ms == 0.0);
        CHECK(run.status != RunStatus::kOk);
      }
    }
  }
}

TEST_CASE("stability: the linear prediction against the simulation across a stability boundary", "[stability]") {
  // The PI-P tuned without a stability constraint (kp = 3.505, ki = 175.5), case 4, El Centro, on
  // a grid of k_e x beta2 (a3, beta1 nominal) across the line where it loses stability. A plant
  // with sigma < -1/s reaches the force limit or diverges; a plant with sigma > 0.1/s finishes ok
  // (a stable loop's sigma is at most the structure's own first-mode decay, about 0.3/s in case 4,
  // so the 1/s would select none); and where the loop grows, the simulated force
  // oscillates at the dominant mode's frequency within 5 %.
  const auto c = pi_p(3.505, 175.5);
  const auto structure = StructureCase::benchmark(4);
  const auto scenario = Scenario::make(structure, GroundMotion::benchmark("el-centro"), 0.4);
  const int n = test::kSanitized ? 4 : 8;
  int unstable = 0, stable = 0, frequencies = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      PlantParameters plant;
      plant.specimen_stiffness_N_per_m = 0.95e6 + 0.30e6 * i / (n - 1);
      plant.beta2_per_s2 = 0.88e5 + 0.24e5 * j / (n - 1);
      const auto m = stability_margins(linearise_loop(structure, kDt_s, plant, c));
      SimulationOptions o;
      o.record_history = m.stability_margin_per_s < -1.0;
      const auto r = simulate(scenario, plant, c, o);
      INFO("ke " << plant.specimen_stiffness_N_per_m << ", beta2 " << plant.beta2_per_s2 << ": sigma "
                 << m.stability_margin_per_s << " 1/s, dominant " << m.dominant_frequency_Hz << " Hz, run "
                 << to_string(r.status));
      if (m.stability_margin_per_s > 0.1) {
        ++stable;
        CHECK(r.status == RunStatus::kOk);
      }
      if (m.stability_margin_per_s < -1.0) {
        ++unstable;
        CHECK((r.status == RunStatus::kForceLimit || r.status == RunStatus::kDiverged));
        // The growing oscillation: upward zero crossings of the force about its mean over the
        // 0.25 s before it first reaches half the force limit (after that it is clipped).
        REQUIRE(r.history);
        const auto& f = r.history->f_m_N;
        const std::size_t window = 1024;
        std::size_t end = 0;
        while (end < f.size() && std::abs(f[end]) < 0.5 * plant.force_limit_N) ++end;
        REQUIRE(end > window);
        double mean = 0.0;
        for (std::size_t k = end - window; k < end; ++k) mean += f[k] / window;
        std::vector<double> ups;
        for (std::size_t k = end - window + 1; k < end; ++k) {
          if (f[k - 1] - mean < 0.0 && f[k] - mean >= 0.0) {
            const double frac = (mean - f[k - 1]) / (f[k] - f[k - 1]);
            ups.push_back((static_cast<double>(k - 1) + frac) * kDt_s);
          }
        }
        REQUIRE(ups.size() >= 4);
        const double hz = static_cast<double>(ups.size() - 1) / (ups.back() - ups.front());
        CHECK(hz == Approx(m.dominant_frequency_Hz).epsilon(0.05));
        ++frequencies;
      }
    }
  }
  CHECK(unstable >= 2);
  CHECK(stable >= (test::kSanitized ? 4 : 10));  // the sanitizers' run: a 4 x 4 grid
  CHECK(frequencies == unstable);
}

TEST_CASE("stability: a blocks controller sampling every 4 ticks is refused by the analysis, its runs keep NaN margins", "[stability]") {
  BlockSpec tf;
  tf.name = "y";
  tf.type = "transfer-function";
  tf.where = "test:1";
  tf.inputs = {"x_d"};
  tf.domain = "z";
  tf.num = {1.0};
  tf.den = {1.0};
  tf.ts_s = 4 * kDt_s;
  tf.has_ts = true;
  BlockDiagramSpec spec;
  spec.blocks = {tf};
  spec.output = "y";
  spec.where = "test:0";
  BlocksController::Options o;
  o.output = "y";
  o.block = std::make_shared<BlockDiagramSpec>(spec);
  const BlocksController c(ControllerContext{kDt_s, {}}, o);
  REQUIRE(c.period_ticks() == 4);
  CHECK_THROWS_WITH(linearise_loop(StructureCase::benchmark(1), kDt_s, PlantParameters{}, c),
                    Catch::Contains("samples every 4 ticks"));
  RunRecord r;
  r.stability_margin_per_s = 1.0;
  record_stability_margins(StructureCase::benchmark(1), kDt_s, PlantParameters{}, c, Fidelity::kExact, r);
  CHECK(std::isnan(r.stability_margin_per_s));
  CHECK(std::isnan(r.delay_margin_ms));
}

TEST_CASE("stability: the 'not-ok' and 'unstable' limit states are continuous across the stability boundary", "[stability]") {
  // The margin-tuned PI-P (kp 3.419, ki 197.4), case 4, El Centro, beta2 = 0.9e5, on the line k_e
  // from 0.95e6 to 1.2e6 N/m where its loop loses stability, and two plants closer to the boundary
  // than the line's step (found by bisection on k_e): each event's value changes sign once along
  // the line; across the stability boundary it increases with the stability margin and changes by
  // no more than between neighbours elsewhere on the line (the old 'not-ok' grade jumped there,
  // from about 0 on the stable side to 1e-3 on the unstable one).
  const auto c = pi_p(3.419, 197.4);
  const auto structure = StructureCase::benchmark(4);
  const auto scenario = Scenario::make(structure, GroundMotion::benchmark("el-centro"), 0.4);
  FailureEvent not_ok, unstable;
  unstable.kind = FailureEvent::Kind::kUnstable;
  const auto run_at = [&](double ke) {
    PlantParameters p;
    p.specimen_stiffness_N_per_m = ke;
    p.beta2_per_s2 = 0.9e5;
    auto r = simulate(scenario, p, c, SimulationOptions{});
    record_stability_margins(structure, kDt_s, p, c, Fidelity::kExact, r);
    return r;
  };
  const int n = test::kSanitized ? 11 : 41;
  std::vector<RunRecord> line;
  for (int i = 0; i < n; ++i) line.push_back(run_at(0.95e6 + 0.25e6 * i / (n - 1)));
  for (const FailureEvent* e : {&not_ok, &unstable}) {
    INFO(e->text());
    int changes = 0;
    for (int i = 0; i + 1 < n; ++i) changes += (e->margin(line[i]) > 0.0) != (e->margin(line[i + 1]) > 0.0);
    CHECK(changes == 1);
  }
  // The boundary between neighbours b and b + 1; two plants a hair either side of it.
  int b = 0;
  while (b + 1 < n && !(line[b].stability_margin_per_s <= 0.0 && line[b + 1].stability_margin_per_s > 0.0)) ++b;
  REQUIRE(b + 1 < n);
  REQUIRE(line[b].status == RunStatus::kOk);  // this controller's loop still finishes just past it
  double lo = 0.95e6 + 0.25e6 * b / (n - 1), hi = 0.95e6 + 0.25e6 * (b + 1) / (n - 1);
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    PlantParameters p;
    p.specimen_stiffness_N_per_m = mid;
    p.beta2_per_s2 = 0.9e5;
    (stability_margins(linearise_loop(structure, kDt_s, p, c)).stability_margin_per_s > 0.0 ? hi : lo) = mid;
  }
  const RunRecord just_unstable = run_at(lo), just_stable = run_at(hi);
  INFO("sigma either side: " << just_unstable.stability_margin_per_s << ", " << just_stable.stability_margin_per_s);
  REQUIRE(just_unstable.stability_margin_per_s <= 0.0);
  REQUIRE(just_stable.stability_margin_per_s > 0.0);
  for (const FailureEvent* e : {&not_ok, &unstable}) {
    INFO(e->text());
    // Increasing through the boundary: line[b], just_unstable, just_stable, line[b + 1].
    const double g0 = e->margin(line[b]), g1 = e->margin(just_unstable), g2 = e->margin(just_stable),
                 g3 = e->margin(line[b + 1]);
    CHECK(g0 <= g1);
    CHECK(g1 <= g2);
    CHECK(g2 <= g3);
    double elsewhere = 0.0;  // the largest change between neighbours that both finished ok, off the boundary
    for (int i = 0; i + 1 < n; ++i) {
      if (i == b || line[i].status != RunStatus::kOk || line[i + 1].status != RunStatus::kOk) continue;
      elsewhere = std::max(elsewhere, std::abs(e->margin(line[i + 1]) - e->margin(line[i])));
    }
    INFO("across the boundary " << g2 - g1 << ", between neighbours elsewhere up to " << elsewhere);
    CHECK(g2 - g1 <= elsewhere);
    CHECK(g2 - g1 <= 0.01 * elsewhere);  // the hair's width apart: nearly equal
  }
}
