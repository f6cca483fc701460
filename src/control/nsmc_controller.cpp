#include "rths/control/nsmc_controller.hpp"

#include <stdexcept>

#include "rths/control/kalman_gain.hpp"

namespace rths {

const OptionsSchema<NsmcController::Options>& NsmcController::schema() {
  static const auto s = [] {
    OptionsSchema<Options> o("nsmc");
    declare_li_sliding_keys(o);
    o.number("kalman_q", &Options::kalman_q, ParameterBounds::non_negative(), "m^2/s^3",
             "estimator process noise Q on u (0: L = 0, the authors' steady-state filter)")
        .number("kalman_r", &Options::kalman_r_m2, ParameterBounds::positive(), "m^2", "estimator measurement noise R");
    return o;
  }();
  return s;
}

bool NsmcController::Options::IsValid(std::string* why) const { return schema().IsValid(*this, why); }

ControllerType NsmcController::type() {
  return controller_type<NsmcController>(
      "nsmc", "Sliding mode controller of Li et al. with a fixed plant model (their NSMC; docs/model.md §15)");
}

NsmcController::NsmcController(const ControllerContext& context, const Options& options)
    : options_(options), dt_s_(context.dt_s) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  law_ = LiSlidingLaw(options.law, context.dt_s);
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -options.law.c_bar_per_s2, -options.law.b_bar_per_s;
  l_ = steady_state_kalman_gain(a, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0), options.kalman_q,
                                options.kalman_r_m2)
           .gain;
}

double NsmcController::evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double>,
                                std::span<double> dxc) const {
  return evaluate_lanes<double>(to_lane_inputs(in), xc, dxc);
}

std::vector<SignalInfo> NsmcController::signal_info() const { return li_sliding_signal_info(); }

void NsmcController::signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double>,
                             std::span<double> out) const {
  li_sliding_signals(xc[kXhat1], xc[kXhat2], xc[kPhi], terms<double>(to_lane_inputs(in), xc), out);
}

}  // namespace rths
