#include <catch2/catch.hpp>

#include "rths/control/pi_p_controller.hpp"
#include "rths/types.hpp"

using namespace rths;

TEST_CASE("PI-P composes A/D, lead, D/A, A/D, PI, D/A and holds its command") {
  const ControllerContext ctx{kDt_s, {}};
  const PiPController c(ctx, {});
  const TustinFilter lead(50.83163360273612, 8570.397339444286, 1.0, 8570.397339444286, kDt_s);
  const TustinFilter pi(2.0, 95.0, 1.0, 0.0, kDt_s);
  const ConverterOptions conv;
  std::vector<double> xd(static_cast<std::size_t>(c.num_discrete_states()), 0.0), dxc;
  double lead_state = 0.0, pi_state = 0.0;
  const double targets[] = {1e-3, 1.5e-3, 2.2e-3, 1.0e-3};
  const double measured[] = {0.0, 2e-4, 9e-4, 1.9e-3};
  for (int k = 0; k < 4; ++k) {
    const ControllerInputs in{k * kDt_s, targets[k], 0.0, 0.0, measured[k], 0.0};
    c.update_discrete(in, {}, xd);
    const double y_p = digital_to_analog(lead.step(analog_to_digital(targets[k], conv), lead_state), conv);
    const double y_gc = digital_to_analog(pi.step(analog_to_digital(y_p - measured[k], conv), pi_state), conv);
    CHECK(c.evaluate(in, {}, xd, dxc) == y_gc);
    // Held: later evaluations in the step (other inputs) return the same command.
    const ControllerInputs stage{(k + 0.5) * kDt_s, 9.0, 9.0, 9.0, 9.0, 9.0};
    CHECK(c.evaluate(stage, {}, xd, dxc) == y_gc);
    std::vector<double> sig(1);
    c.signals(in, {}, xd, sig);
    CHECK(sig[0] == y_p);
  }
}

TEST_CASE("PI-P options are validated") {
  PiPController::Options o;
  o.lead_a0_per_s = 0.0;
  std::string why;
  CHECK_FALSE(o.IsValid(&why));
  // The message names the study key (lead_a0), its unit and the range, not the C++ field.
  CHECK_THAT(why, Catch::Contains("'lead_a0' = 0 1/s, expected > 0"));
  CHECK_THAT(why, !Catch::Contains("_per_s"));
  CHECK_THROWS_AS(PiPController(ControllerContext{kDt_s, {}}, o), std::invalid_argument);
}
