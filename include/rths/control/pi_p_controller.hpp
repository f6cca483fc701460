// The benchmark's demo controller PI-P (docs/model.md §5): a discrete phase-lead compensator on
// the target and a discrete PI tracking controller, with A/D and D/A converters.
#pragma once

#include <string>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/control/converters.hpp"
#include "rths/control/tustin_filter.hpp"

namespace rths {

/// Control law, at each tick k (all discrete, Tustin at the loop's dt):
///   y_p  = DA( G_T( AD(x_d) ) ),      G_T(s) = (lead_b1 s + lead_b0)/(s + lead_a0)
///   y_gc = DA( PI( AD(y_p − x_m) ) ), PI(s) = Kp + Ki/s
/// y_gc is held over the step. No continuous states; discrete states: the lead filter's state,
/// the PI's state, y_p and the held command y_gc. Logged signal: y_p (the compensated target).
class PiPController final : public Controller, public BuiltForLoopStep, public LinearisableController {
 public:
  struct Options {
    double kp = 2.0;                          ///< proportional gain, dimensionless
    double ki_per_s = 95.0;                   ///< integral gain, s⁻¹
    double lead_b1_s = 50.83163360273612;     ///< G_T numerator s-coefficient, s
    double lead_b0 = 8570.397339444286;       ///< G_T numerator constant, s⁻¹·(unit gain·a0)
    double lead_a0_per_s = 8570.397339444286; ///< G_T pole, s⁻¹ (> 0)
    ConverterOptions converters;              ///< A/D and D/A range and resolution

    /// False (with `why` naming the study key, e.g. lead_a0) for non-finite values, a0 ≤ 0,
    /// range ≤ 0 or resolution ≤ 0.
    bool IsValid(std::string* why) const;
  };

  /// The study keys: kp, ki (1/s), lead_b1 (s), lead_b0 (1/s), lead_a0 (1/s), converter_range (m),
  /// converter_resolution (m); absent ones keep the benchmark's values above.
  static const OptionsSchema<Options>& schema();
  /// The registry entry "pi-p" (controller_registry.hpp).
  static ControllerType type();

  /// Throws std::invalid_argument with IsValid's message for invalid options.
  PiPController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "pi-p"; }
  int num_discrete_states() const override { return 4; }
  void update_discrete(const ControllerInputs& in, std::span<const double> xc,
                       std::span<double> xd) const override;
  double evaluate(const ControllerInputs& in, std::span<const double> xc,
                  std::span<const double> xd, std::span<double> dxc) const override;
  std::vector<SignalInfo> signal_info() const override;
  void signals(const ControllerInputs& in, std::span<const double> xc,
               std::span<const double> xd, std::span<double> out) const override;

  const Options& options() const { return options_; }
  double built_for_dt_s() const override { return dt_s_; }
  bool linear_law() const override { return true; }
  /// PI-P with ideal converters.
  std::unique_ptr<Controller> idealised() const override;

  /// The control law for any lane type (rths/numerics/lanes.hpp): update_discrete and the
  /// batched kernel both run it, so a lane of a batch computes what one run computes.
  template <class L>
  RTHS_INLINE void update_discrete_lanes(const LaneInputs<L>& in, std::span<L> xd) const {
    const Converter& c = converter_;
    const L y_p = c.digital_to_analog(lead_.step(c.analog_to_digital(in.x_d_m), xd[kLeadState]));
    const L error = c.analog_to_digital(y_p - in.x_m_m);
    xd[kCompensatedTarget] = y_p;
    xd[kCommand] = c.digital_to_analog(pi_.step(error, xd[kPiState]));
  }
  /// The held command y_gc, m.
  template <class L>
  RTHS_INLINE L command_lanes(std::span<const L> xd) const {
    return xd[kCommand];
  }

 private:
  static constexpr int kLeadState = 0;
  static constexpr int kPiState = 1;
  static constexpr int kCompensatedTarget = 2;
  static constexpr int kCommand = 3;
  Options options_;
  double dt_s_;  // the loop step the Tustin filters were discretised at, s
  Converter converter_;
  TustinFilter lead_;
  TustinFilter pi_;
};

}  // namespace rths
