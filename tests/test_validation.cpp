// Validation against the published benchmark results (docs/model.md §5).
#include <catch2/catch.hpp>

#include "rths/campaign/campaign_runner.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/reliability/design_point.hpp"
#include "rths/reliability/monte_carlo.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/reliability/subset_simulation.hpp"
#include "rths/reliability/worst_case.hpp"
#include "rths/stability/linearised_loop.hpp"
#include "rths/stability/stability_margins.hpp"
#include "rths/stability/stability_study.hpp"
#include "rths/study/distribution.hpp"
#include "rths/tune/tuner.hpp"
#include "rths/simulation/published_results.hpp"
#include "rths/simulation/simulation.hpp"

using namespace rths;

namespace {

const Scenario& el_centro(int c) {
  static const std::vector<Scenario> all = [] {
    std::vector<Scenario> v;
    const auto motion = GroundMotion::benchmark("el-centro");
    for (int i = 1; i <= 4; ++i) v.push_back(Scenario::make(StructureCase::benchmark(i), motion, 0.4));
    return v;
  }();
  return all[static_cast<std::size_t>(c - 1)];
}

SimulationResult run(const std::string& type, int c, Fidelity fidelity) {
  ControllerSpec spec;
  spec.type = type;
  const auto controller = make_controller(spec, {kDt_s, {}});
  SimulationOptions o;
  o.fidelity = fidelity;
  o.noise_key = {1, static_cast<std::uint64_t>(c)};
  return simulate(el_centro(c), {}, *controller, o);
}

}  // namespace

TEST_CASE("PI-P reproduces the published Table 4 (El Centro, nominal plant, cases 1-4)") {
  for (int c = 1; c <= 4; ++c) {
    const auto r = run("pi-p", c, Fidelity::kSimulink);
    REQUIRE(r.status == RunStatus::kOk);
    const auto& pub = kPublishedPiPElCentro[static_cast<std::size_t>(c - 1)];
    INFO("case " << c);
    CHECK(r.criteria[0] == pub[0]);  // J1 equal
    for (int j : {1, 3, 5, 6, 7, 8}) {  // J2, J4, J6–J9: within 2 %
      INFO("J" << j + 1 << " = " << r.criteria[j] << ", published " << pub[j]);
      CHECK(r.criteria[j] == Approx(pub[j]).epsilon(0.02));
    }
    for (int j : {2, 4}) {  // J3, J5 (peaks move with the noise realisation): within 5 %
      INFO("J" << j + 1 << " = " << r.criteria[j] << ", published " << pub[j]);
      CHECK(r.criteria[j] == Approx(pub[j]).epsilon(0.05));
    }
  }
}

TEST_CASE("SMC beats PI-P on J2-J9 in all four cases (nominal plant, El Centro)") {
  for (int c = 1; c <= 4; ++c) {
    const auto pip = run("pi-p", c, Fidelity::kExact);
    const auto smc = run("smc", c, Fidelity::kExact);
    REQUIRE(pip.finished());
    REQUIRE(smc.finished());
    for (int j = 1; j < kNumCriteria; ++j) {
      INFO("case " << c << " J" << j + 1 << ": SMC " << smc.criteria[j] << ", PI-P " << pip.criteria[j]);
      CHECK(smc.criteria[j] < pip.criteria[j]);
    }
  }
}

TEST_CASE("every options struct's IsValid takes a null reason (Ceres' IsValid(std::string*) contract)") {
  // A bad value in each: IsValid(nullptr) says false and writes nothing (a crash under the
  // sanitizers where it wrote through the null pointer).
  rths::CampaignRunOptions run;
  run.threads = -1;
  CHECK_FALSE(run.IsValid(nullptr));
  rths::TuneOptions tune;
  tune.threads = -1;
  CHECK_FALSE(tune.IsValid(nullptr));
  tune = {};
  tune.log_interval_s = 0.0;
  CHECK_FALSE(tune.IsValid(nullptr));
  rths::ReliabilityOptions reliability;
  reliability.threads = -1;
  CHECK_FALSE(reliability.IsValid(nullptr));
  rths::StabilityStudyOptions stability;
  stability.threads = -1;
  CHECK_FALSE(stability.IsValid(nullptr));
  rths::SubsetOptions subset;
  subset.conditional_probability = 0.6;
  CHECK_FALSE(subset.IsValid(nullptr));
  rths::MonteCarloOptions monte_carlo;
  monte_carlo.batch = 0;
  CHECK_FALSE(monte_carlo.IsValid(nullptr));
  rths::DesignPointOptions form;
  form.step = -1.0;
  CHECK_FALSE(form.IsValid(nullptr));
  rths::WorstCaseOptions worst;
  worst.half_width = 0.0;
  CHECK_FALSE(worst.IsValid(nullptr));
  rths::SimulationOptions simulation;
  simulation.divergence_limit_m = -1.0;
  CHECK_FALSE(simulation.IsValid(nullptr));
  rths::LinearisationOptions linearisation;
  linearisation.step = 0.0;
  CHECK_FALSE(linearisation.IsValid(nullptr));
  rths::StabilityOptions margins;
  margins.sweep_points = 1;
  CHECK_FALSE(margins.IsValid(nullptr));
  rths::PlantParameters plant;
  plant.specimen_stiffness_N_per_m = -1.0;
  CHECK_FALSE(plant.IsValid(nullptr));
  rths::PiPController::Options pip;
  pip.lead_a0_per_s = 0.0;
  CHECK_FALSE(pip.IsValid(nullptr));
  rths::SmcController::Options smc;
  smc.d_s = 0.0;
  CHECK_FALSE(smc.IsValid(nullptr));
  rths::Distribution normal;
  normal.kind = rths::Distribution::Kind::kNormal;
  normal.std = 0.0;
  CHECK_FALSE(normal.IsValid(nullptr));
}
