// The smallest useful rths controller plug-in: a proportional tracking controller with a
// feedforward of the target, y_gc = x_d + kp (x_d − x_m). No states, one parameter.
#include <rths/plugin.hpp>

class ProportionalController final : public rths::Controller {
 public:
  ProportionalController(const rths::ControllerContext&, const rths::ControllerParameters& p)
      : kp_(p.number("kp", 2.0, rths::ParameterBounds::non_negative())) {}

  std::string name() const override { return "proportional"; }

  // Called at every RK4 stage: the command y_gc (m) from the targets and measurements.
  double evaluate(const rths::ControllerInputs& in, std::span<const double>, std::span<const double>,
                  std::span<double>) const override {
    return in.x_d_m + kp_ * (in.x_d_m - in.x_m_m);
  }

 private:
  double kp_;  // proportional gain, dimensionless
};

RTHS_CONTROLLER_PLUGIN(ProportionalController)
