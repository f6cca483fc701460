// ASMC's Kalman covariance floor (AsmcController::Options::kalman_floor_m2): under it the law
// takes Π as 0, and over a record the floor changes no command, estimate or criterion.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rths/control/asmc_controller.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/simulation/simulation.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

std::shared_ptr<Controller> asmc(const std::vector<std::pair<std::string, double>>& p) {
  ControllerSpec spec;
  spec.type = "asmc";
  for (const auto& [k, v] : p) spec.parameters.set(k, v, "test");
  return make_controller(spec, ControllerContext{kDt_s, {}});
}

using rths::test::same_bits;

/// dx/dt of `c` at its initial state, with a measured displacement that makes the innovation
/// (and so K's term) non-zero.
std::vector<double> derivative_at_rest(const Controller& c) {
  std::vector<double> xc(static_cast<std::size_t>(c.num_continuous_states()), 0.0), dxc(xc.size(), 0.0);
  c.initialize(xc, {});
  const ControllerInputs in{.t_s = 0.0, .x_d_m = 1e-3, .v_d_mps = 0.0, .a_d_mps2 = 0.0, .x_m_m = 2e-3, .f_m_N = 0.0};
  dxc.push_back(c.evaluate(in, xc, {}, dxc));
  return dxc;
}

}  // namespace

TEST_CASE("ASMC takes its Kalman covariance as 0 under the floor, and as it is above") {
  // Π(0) = 1e-250 I, under the default floor: the law is that of Π = 0.
  const auto under = derivative_at_rest(*asmc({{"kalman_p0", 1e-250}}));
  const auto zero = derivative_at_rest(*asmc({{"kalman_p0", 0.0}, {"kalman_floor", 0.0}}));
  const auto unfloored = derivative_at_rest(*asmc({{"kalman_p0", 1e-250}, {"kalman_floor", 0.0}}));
  REQUIRE(under.size() == zero.size());
  for (std::size_t i = 0; i < under.size(); ++i) {
    INFO("entry " << i);
    CHECK(same_bits(under[i], zero[i]));
  }
  CHECK(under != unfloored);  // without the floor, Π = 1e-250 I is used as it is
  // The default Π(0) is far above the floor: the floor changes nothing.
  CHECK(derivative_at_rest(*asmc({})) == derivative_at_rest(*asmc({{"kalman_floor", 0.0}})));
}

TEST_CASE("ASMC's Kalman floor is reached in a record and changes no command, estimate or criterion") {
  int stalled_subnormal = 0;
  for (int c = 1; c <= 4; ++c) {
    INFO("case " << c);
    const auto scenario = Scenario::make(StructureCase::benchmark(c), GroundMotion::benchmark("el-centro"), 0.4);
    SimulationOptions o;
    o.record_history = true;
    const auto floored = simulate(scenario, {}, *asmc({}), o);
    const auto exact = simulate(scenario, {}, *asmc({{"kalman_floor", 0.0}}), o);
    REQUIRE(floored.status == RunStatus::kOk);
    REQUIRE(exact.status == RunStatus::kOk);
    for (int j = 0; j < kNumCriteria; ++j) CHECK(same_bits(floored.criteria[j], exact.criteria[j]));
    const auto& h = *floored.history;
    const auto& e = *exact.history;
    CHECK(std::equal(h.y_gc_m.begin(), h.y_gc_m.end(), e.y_gc_m.begin(), e.y_gc_m.end()));
    CHECK(std::equal(h.x_m_m.begin(), h.x_m_m.end(), e.x_m_m.begin(), e.x_m_m.end()));
    REQUIRE(h.signals.size() == 9);  // x_hat1, x_hat2, u, phi, e, x0d, alpha1, alpha2, k1
    for (std::size_t s = 0; s + 1 < h.signals.size(); ++s) {
      INFO("signal " << s);
      CHECK(std::equal(h.signals[s].begin(), h.signals[s].end(), e.signals[s].begin(), e.signals[s].end()));
    }
    // K1 starts at Π(0)/R, and the floor takes it to 0 before the record ends; without the floor
    // it can end among the subnormal numbers, where Π's decay stalls (cases 1, 2 and 4).
    const auto& k1 = h.signals[8];
    const auto& k1_exact = e.signals[8];
    CHECK(k1.front() == Approx(1e-10 / 2.56e-10));
    CHECK(k1.back() == 0.0);
    const double last = std::abs(k1_exact.back());
    if (last != 0.0 && last < std::numeric_limits<double>::min()) ++stalled_subnormal;
  }
  CHECK(stalled_subnormal >= 1);
}
