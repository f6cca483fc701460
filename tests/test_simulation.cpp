#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rths/control/controller_factory.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/error.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/simulation.hpp"

using namespace rths;

namespace {

const Scenario& short_scenario() {
  // The first 6 s of El Centro: the strong motion's onset, quick to simulate.
  static const Scenario s = [] {
    const auto el = GroundMotion::benchmark("el-centro");
    std::vector<double> t, a;
    for (std::size_t i = 0; i < el.record_time_s().size() && el.record_time_s()[i] <= 6.0; ++i) {
      t.push_back(el.record_time_s()[i]);
      a.push_back(el.record_accel_mps2()[i]);
    }
    return Scenario::make(StructureCase::benchmark(1), GroundMotion::from_record("el-centro-6s", t, a, "test"), 0.4);
  }();
  return s;
}

std::shared_ptr<Controller> built_in(const std::string& type) {
  ControllerSpec spec;
  spec.type = type;
  return make_controller(spec, ControllerContext{});
}

/// A continuous test controller: one state with xc' = 1 (so xc = t), command 0, logs xc.
class ClockController final : public Controller {
 public:
  std::string name() const override { return "clock"; }
  int num_continuous_states() const override { return 1; }
  double evaluate(const ControllerInputs&, std::span<const double>, std::span<const double>,
                  std::span<double> dxc) const override {
    dxc[0] = 1.0;
    return 0.0;
  }
  std::vector<SignalInfo> signal_info() const override { return {{"clock", "s", "integrated time"}}; }
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double>,
               std::span<double> out) const override {
    out[0] = xc[0] - in.t_s;  // 0 when the state is integrated with the loop
  }
};

/// Counts ticks in a discrete state and logs it with its clock state: shows when signals() is
/// called within a tick.
class TickCounter final : public Controller {
 public:
  std::string name() const override { return "tick-counter"; }
  int num_continuous_states() const override { return 1; }
  int num_discrete_states() const override { return 1; }
  void update_discrete(const ControllerInputs&, std::span<const double>, std::span<double> xd) const override {
    xd[0] += 1.0;
  }
  double evaluate(const ControllerInputs&, std::span<const double>, std::span<const double>,
                  std::span<double> dxc) const override {
    dxc[0] = 1.0;
    return 0.0;
  }
  std::vector<SignalInfo> signal_info() const override {
    return {{"xc", "s", "clock state"}, {"ticks", "1", "discrete updates so far"}, {"t", "s", "input time"}};
  }
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override {
    out[0] = xc[0];
    out[1] = xd[0];
    out[2] = in.t_s;
  }
};

/// Throws once t passes 1 s.
class ThrowingController final : public Controller {
 public:
  std::string name() const override { return "thrower"; }
  double evaluate(const ControllerInputs& in, std::span<const double>, std::span<const double>,
                  std::span<double>) const override {
    if (in.t_s > 1.0) throw std::runtime_error("deliberate failure");
    return 0.0;
  }
};

}  // namespace

TEST_CASE("a run is a pure function of its inputs and noise key") {
  const auto pip = built_in("pi-p");
  SimulationOptions o;
  o.noise_key = {42, 7};
  const auto a = simulate(short_scenario(), {}, *pip, o);
  const auto b = simulate(short_scenario(), {}, *pip, o);
  REQUIRE(a.status == RunStatus::kOk);
  for (int j = 0; j < kNumCriteria; ++j) CHECK(a.criteria[j] == b.criteria[j]);
  o.noise_key = {43, 7};
  const auto c = simulate(short_scenario(), {}, *pip, o);
  CHECK(c.criteria[2] != a.criteria[2]);
}

TEST_CASE("continuous controller states are integrated with the loop at every stage") {
  const ClockController clock;
  SimulationOptions o;
  o.record_history = true;
  const auto r = simulate(short_scenario(), {}, clock, o);
  REQUIRE(r.history);
  const auto& drift = r.history->signals.at(0);
  REQUIRE(drift.size() == static_cast<std::size_t>(short_scenario().num_ticks()));
  double worst = 0.0;
  for (double d : drift) worst = std::max(worst, std::abs(d));
  CHECK(worst < 1e-9);
  CHECK(r.history->t_s.back() == Approx((short_scenario().num_ticks() - 1) * kDt_s));
}

TEST_CASE("a diverging run is a recorded status with its stop time, not a crash") {
  ControllerSpec spec;
  spec.type = "pi-p";
  spec.parameters.set("kp", 400.0);  // far beyond the stability margin
  const auto unstable = make_controller(spec, {kDt_s, {}});
  PlantParameters p;
  p.force_limit_N = 1e12;  // nothing bounds the growth
  const auto r = simulate(short_scenario(), p, *unstable, {});
  CHECK(r.status == RunStatus::kDiverged);
  CHECK(r.stop_time_s < 6.0);
  CHECK(r.ticks < short_scenario().num_ticks());
  CHECK(std::isnan(r.criteria[1]));
  CHECK_THAT(r.message, Catch::Contains("ran away"));
  CHECK(r.force_margin <= -1.0);
  CHECK(r.force_margin == graded_margin(0.0, 1.0, static_cast<std::size_t>(r.ticks), short_scenario().num_ticks()));
}

TEST_CASE("a controller that throws marks the run as an error") {
  const ThrowingController thrower;
  const auto r = simulate(short_scenario(), {}, thrower, {});
  CHECK(r.status == RunStatus::kError);
  CHECK_THAT(r.message, Catch::Contains("deliberate failure") && Catch::Contains("thrower"));
  CHECK(r.stop_time_s == Approx(1.0).margin(2 * kDt_s));
}

TEST_CASE("reaching the force limit is flagged and the run still has criteria") {
  PlantParameters p;
  p.force_limit_N = 50.0;
  const auto pip = built_in("pi-p");
  const auto r = simulate(short_scenario(), p, *pip, {});
  CHECK(r.force_saturated);
  CHECK(r.status == RunStatus::kForceLimit);
  CHECK(std::isfinite(r.criteria[1]));
  const auto nominal = simulate(short_scenario(), {}, *pip, {});
  CHECK_FALSE(nominal.force_saturated);
  CHECK(nominal.peak_force_N < 8900.0);
  // Graded margins: positive within the limit, at most 0 at it; the peak over the ticks and the
  // stages is at least the ticks' peak.
  CHECK(nominal.force_margin > 0.0);
  CHECK(nominal.force_margin < 1.0);
  CHECK(nominal.force_margin <= 1.0 - nominal.peak_force_N / PlantParameters{}.force_limit_N);
  CHECK(r.force_margin <= 0.0);
  CHECK(r.force_margin > -1.0);
  CHECK(nominal.peak_command_m > 0.0);
  CHECK(nominal.command_margin == 1.0 - nominal.peak_command_m / kCommandRange_m);
  // A smaller limit, a smaller margin: the margin orders plants continuously.
  PlantParameters tighter;
  tighter.force_limit_N = 0.9 * PlantParameters{}.force_limit_N;
  const auto closer = simulate(short_scenario(), tighter, *pip, {});
  CHECK(closer.force_margin < nominal.force_margin);
}

TEST_CASE("graded margins: 1 - peak/limit at the end, below -1 and lower the earlier a run stopped") {
  CHECK(graded_margin(50.0, 100.0, 10, 10) == 0.5);
  CHECK(graded_margin(200.0, 100.0, 10, 10) == -0.5);
  CHECK(graded_margin(1e9, 100.0, 10, 10) > -1.0);
  CHECK(graded_margin(100.0, 100.0, 10, 10) == 0.0);
  CHECK(graded_margin(std::numeric_limits<double>::quiet_NaN(), 100.0, 10, 10) == 0.0);
  CHECK(graded_margin(50.0, 100.0, 9, 10) == Approx(-1.1));
  CHECK(graded_margin(50.0, 100.0, 2, 10) < graded_margin(50.0, 100.0, 9, 10));
}

TEST_CASE("the estimate as tracking signal needs a controller that reports one") {
  SimulationOptions o;
  o.tracking_signal = TrackingSignal::kEstimate;
  const auto pip = built_in("pi-p");
  CHECK_THROWS_AS(simulate(short_scenario(), {}, *pip, o), InputError);
  const auto smc = built_in("smc");
  const auto est = simulate(short_scenario(), {}, *smc, o);
  const auto meas = simulate(short_scenario(), {}, *smc, {});
  REQUIRE(est.finished());
  CHECK(est.criteria[1] != meas.criteria[1]);
  CHECK(est.criteria[6] == meas.criteria[6]);  // J6–J9 do not use the tracking signal
}

TEST_CASE("fidelity simulink differs from exact only slightly") {
  const auto pip = built_in("pi-p");
  SimulationOptions o;
  const auto exact = simulate(short_scenario(), {}, *pip, o);
  o.fidelity = Fidelity::kSimulink;
  const auto sim = simulate(short_scenario(), {}, *pip, o);
  CHECK(sim.criteria[1] != exact.criteria[1]);
  CHECK(sim.criteria[1] == Approx(exact.criteria[1]).epsilon(0.02));
}

TEST_CASE("the SMC runs with a Kalman-filtered estimator (Q > 0)") {
  ControllerSpec spec;
  spec.type = "smc";
  spec.parameters.set("kalman_q", 1e4);
  const auto smc = make_controller(spec, {kDt_s, {}});
  CHECK(static_cast<const SmcController&>(*smc).estimator_gain().norm() > 0.0);
  SimulationOptions o;
  o.record_history = true;
  const auto r = simulate(short_scenario(), {}, *smc, o);
  REQUIRE(r.finished());
  // The estimate follows the measurement to within about the sensor noise (σ = 1.6e-5 m).
  const auto& xhat = r.history->signals.at(0);
  double ss = 0.0;
  for (std::size_t k = 0; k < xhat.size(); ++k) ss += std::pow(xhat[k] - r.history->x_m_m[k], 2);
  CHECK(std::sqrt(ss / static_cast<double>(xhat.size())) < 2.5 * 1.6e-5);
}

TEST_CASE("invalid plant or options are rejected before running") {
  PlantParameters p;
  p.specimen_mass_kg = 0.0;
  const auto pip = built_in("pi-p");
  CHECK_THROWS_WITH(simulate(short_scenario(), p, *pip, {}), Catch::Contains("specimen_mass_kg"));
  SimulationOptions o;
  o.divergence_limit_m = -1.0;
  CHECK_THROWS_WITH(simulate(short_scenario(), {}, *pip, o), Catch::Contains("divergence_limit_m"));
}

TEST_CASE("a run without excitation has undefined criteria and says so") {
  const auto quiet = Scenario::make(StructureCase::benchmark(1),
                                    GroundMotion::from_record("silence", {0.0, 1.0}, {0.0, 0.0}, "test"), 0.4);
  const auto r = simulate(quiet, {}, *built_in("pi-p"), {});
  CHECK(r.status == RunStatus::kError);
  CHECK_THAT(r.message, Catch::Contains("zero variance"));
}

TEST_CASE("signals are logged after the discrete update and before RK4, as controller.hpp says") {
  const TickCounter counter;
  SimulationOptions o;
  o.record_history = true;
  const auto r = simulate(short_scenario(), {}, counter, o);
  REQUIRE(r.history);
  const auto& h = *r.history;
  REQUIRE(h.signals.size() == 3);
  for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{100}, h.t_s.size() - 1}) {
    INFO("tick " << k);
    CHECK(h.signals[2][k] == h.t_s[k]);                          // the inputs of t_k
    CHECK(h.signals[1][k] == static_cast<double>(k + 1));        // xd after tick k's update
    CHECK(h.signals[0][k] == Approx(h.t_s[k]).margin(1e-12));    // xc(t_k), not xc(t_k+1)
  }
}

TEST_CASE("a controller built for another loop step than the scenario's is refused, alone and in a batch") {
  // PI-P's Tustin filters and SMC's lead filters are discretised at the context's step: run at
  // another step they would compute a different controller without a word.
  const Scenario scenario = short_scenario();
  for (const char* type : {"pi-p", "smc"}) {
    INFO(type);
    ControllerSpec spec;
    spec.type = type;
    const auto wrong = make_controller(spec, ControllerContext{.dt_s = 1.0 / 2048.0});
    CHECK_THROWS_WITH(simulate(scenario, {}, *wrong, {}),
                      Catch::Contains(std::string("controller '") + type + "' was built for a loop step of 0.00048828125 s") &&
                          Catch::Contains("the scenario's step is 0.000244140625 s"));
    const std::vector<PlantParameters> plants(2);
    const std::vector<SimulationOptions> options(2);
    CHECK_THROWS_AS(simulate_batch(scenario, plants, *wrong, options), InputError);
    const auto right = make_controller(spec, ControllerContext{});
    CHECK(simulate(scenario, {}, *right, {}).status == RunStatus::kOk);
  }
  // A controller that does not say what it was built for (a test's own) is not checked.
  const ClockController clock;
  CHECK_NOTHROW(simulate(scenario, {}, clock, {}));
}
