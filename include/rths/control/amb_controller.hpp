// AMB, the adaptive model-based compensator of Gálmez and Fermandois for the RTHS benchmark, as in
// its authors' model (FermandoisLab/RobustAMBCvRTHS; docs/model.md §14). The command is an
// inverse model of the transfer system applied to the target, whose four coefficients adapt by
// a normalised gradient law on the measured response.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/converters.hpp"
#include "rths/control/digital_filter.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Law, at the loop's rate dt for the discrete parts:
///   φ_t = D [x_d,k … x_d,k−3]          backward differences: [x, ẋ, ẍ, x⃛] of the target
///   φ_m = D [B(x_m)_k … B(x_m)_k−3]    the same of the measured displacement through B
///   x_c = aᵀ φ_t,   y_gc = DA(x_c)      a = max(θ, 0), the adapted coefficients (clipped at 0)
///   θ'  = Γ e φ_m,  e = (B(x_c)_k − aᵀ φ_m)/(1 + φ_mᵀ φ_m)      continuous, through the loop's RK4
/// with D's rows [1 0 0 0], [1 −1 0 0]/dt, [1 −2 1 0]/dt², [1 −3 3 −1]/dt³, B the fourth-order
/// 20 Hz Butterworth low-pass (digital_filter.hpp), Γ = diag(10^[8.4 6.2 2.1 0.8]) and θ(0) the
/// inverse of the third-order load-system model of the nominal plant (initial_coefficients).
/// φ_t, φ_m and B(x_c)_k are computed at each tick from the samples and θ(t_k) and held over the
/// step; x_c and θ' follow θ through the RK4 stages, as the authors' Simulink model (ode4) does.
/// Continuous states (4): θ. Discrete states (23): the target's last 3 samples, B(x_m)'s 4
/// states, B(x_m)'s last 3 outputs, B(x_c)'s 4 states, the held φ_t (4), φ_m (4) and B(x_c)_k.
/// Logged: x_c (m), a0 … a3, e (m).
class AmbController final : public Controller, public BuiltForLoopStep, public LinearisableController {
 public:
  struct Options {
    double log10_gamma0 = 8.4;     ///< Γ's first entry is 10^this, 1/s (gain of a0's adaptation)
    double log10_gamma1 = 6.2;     ///< Γ's second, for a1 (s)
    double log10_gamma2 = 2.1;     ///< Γ's third, for a2 (s²)
    double log10_gamma3 = 0.8;     ///< Γ's fourth, for a3 (s³)
    bool adapt = true;             ///< false: θ stays at θ(0) (the model-based compensator alone)
    double filter_cutoff_Hz = 20.0;  ///< B's cut-off, Hz (0 < cut-off < half the loop rate)
    double model_gain = 1.0;       ///< command gain of the initial load-system model (the authors' 1)
    ConverterOptions converters;   ///< D/A range and resolution

    /// False (with `why` naming the study key and value) for invalid values.
    bool IsValid(std::string* why) const;
  };

  /// The study keys: log10_gamma0 … log10_gamma3, adapt, filter_cutoff (Hz), model_gain,
  /// converter_range (m), converter_resolution (m).
  static const OptionsSchema<Options>& schema();
  /// The registry entry "amb" (controller_registry.hpp).
  static ControllerType type();

  /// θ(0): the coefficients [a0, a1, a2, a3] of the inverse of the third-order model
  /// g a1β0 / ((s² + β1 s + β2)((1 + a2) s + a3) + a1β0) of the authors' load system without
  /// specimen (unit stiffness), with g = model_gain; units 1, s, s², s³.
  static std::array<double, 4> initial_coefficients(const PlantParameters& nominal, double model_gain);

  /// Throws std::invalid_argument with IsValid's message for invalid options.
  AmbController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "amb"; }
  static constexpr int kNumContinuousStates = 4;
  static constexpr int kNumDiscreteStates = 23;
  int num_continuous_states() const override { return frozen_ ? 0 : kNumContinuousStates; }
  int num_discrete_states() const override { return kNumDiscreteStates; }
  void initialize(std::span<double> xc, std::span<double> xd) const override;
  void update_discrete(const ControllerInputs& in, std::span<const double> xc, std::span<double> xd) const override;
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override;
  std::vector<SignalInfo> signal_info() const override;
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override;

  const Options& options() const { return options_; }
  const std::array<double, 4>& theta0() const { return theta0_; }
  const DigitalFilter<4>& noise_filter() const { return filter_; }
  double built_for_dt_s() const override { return dt_s_; }
  /// The idealised AMB has its coefficients frozen at θ(0) and ideal converters: a linear
  /// feedforward compensator. (θ's adaptation is neutral at rest, θ' = 0 to first order, so the
  /// one-tick map of the adaptive loop has four unit eigenvalues whatever the plant; the margins
  /// are those of the loop as the test starts.)
  bool linear_law() const override { return true; }
  std::unique_ptr<Controller> idealised() const override;
  bool frozen_adaptation() const override { return true; }

  /// Step 1 of the timing contract for any lane type: the tick's samples into the held values.
  template <class L>
  RTHS_INLINE void update_discrete_lanes(const LaneInputs<L>& in, std::span<const L> xc, std::span<L> xd) const {
    L phi_t[4], phi_m[4];
    differences(in.x_d_m, xd.subspan(kTargetHistory, 3), phi_t);
    const L filtered = filter_.step(in.x_m_m, xd.subspan(kMeasuredFilter, 4));
    differences(filtered, xd.subspan(kFilteredHistory, 3), phi_m);
    L x_c = 0.0;
    for (int i = 0; i < 4; ++i) x_c += coefficient(xc, i) * phi_t[i];
    const L filtered_command = filter_.step(x_c, xd.subspan(kCommandFilter, 4));
    for (int i = 0; i < 4; ++i) {
      xd[kPhiTarget + i] = phi_t[i];
      xd[kPhiMeasured + i] = phi_m[i];
    }
    xd[kFilteredCommand] = filtered_command;
  }

  /// Step 3 for any lane type: y_gc (m) and θ'.
  template <class L>
  RTHS_INLINE L evaluate_lanes(std::span<const L> xc, std::span<const L> xd, std::span<L> dxc) const {
    L x_c = 0.0;
    for (int i = 0; i < 4; ++i) x_c += coefficient(xc, i) * xd[kPhiTarget + i];
    if (!frozen_) {
      const L e = adaptation_error(xc, xd);
      for (int i = 0; i < 4; ++i) dxc[i] = gamma_[i] * e * xd[kPhiMeasured + i];
    }
    return converter_.digital_to_analog(x_c);
  }

 private:
  AmbController(const ControllerContext& context, const Options& options, bool frozen);

  static constexpr int kTargetHistory = 0, kMeasuredFilter = 3, kFilteredHistory = 7, kCommandFilter = 10,
                       kPhiTarget = 14, kPhiMeasured = 18, kFilteredCommand = 22;

  /// a_i = max(θ_i, 0), or θ(0)_i when frozen.
  template <class L>
  RTHS_INLINE L coefficient(std::span<const L> xc, int i) const {
    return frozen_ ? L(theta0_[i]) : larger_of(xc[i], L(0.0));
  }
  /// e = (B(x_c)_k − aᵀ φ_m)/(1 + φ_mᵀ φ_m), m.
  template <class L>
  RTHS_INLINE L adaptation_error(std::span<const L> xc, std::span<const L> xd) const {
    L model = 0.0, norm2 = 1.0;
    for (int i = 0; i < 4; ++i) {
      const L p = xd[kPhiMeasured + i];
      model += coefficient(xc, i) * p;
      norm2 += p * p;
    }
    return (xd[kFilteredCommand] - model) / norm2;
  }
  /// φ = D [u, h0, h1, h2] with h the last three samples (newest first), each row summed from
  /// its first coefficient on as a direct-form FIR does; then h shifted.
  template <class L>
  RTHS_INLINE void differences(const L& u, std::span<L> h, L* phi) const {
    phi[0] = u;
    phi[1] = fir_[1][0] * u + fir_[1][1] * h[0];
    phi[2] = fir_[2][0] * u + fir_[2][1] * h[0] + fir_[2][2] * h[1];
    phi[3] = fir_[3][0] * u + fir_[3][1] * h[0] + fir_[3][2] * h[1] + fir_[3][3] * h[2];
    h[2] = h[1];
    h[1] = h[0];
    h[0] = u;
  }

  Options options_;
  ControllerContext context_;  // for idealised()
  bool frozen_;
  double dt_s_;
  std::array<std::array<double, 4>, 4> fir_;  // D: rows [1 0 0 0], [1 −1 0 0]/dt, [1 −2 1 0]/dt², [1 −3 3 −1]/dt³
  std::array<double, 4> gamma_;        // Γ's diagonal
  std::array<double, 4> theta0_;       // θ(0)
  DigitalFilter<4> filter_;            // B
  Converter converter_;
};

}  // namespace rths
