// The virtual RTHS loop. Read this file top to bottom to follow one run:
// state layout → per-stage derivative (structure, sensors, controller, plant) → per-tick order
// (measure, discrete update, log, RK4, force delay) → criteria.
#include "rths/simulation/simulation.hpp"

#include <cmath>
#include <exception>
#include <string>

#include "rths/error.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/plant/transfer_system.hpp"
#include "rths/simulation/rk4.hpp"

namespace rths {

std::string_view to_string(Fidelity f) { return f == Fidelity::kExact ? "exact" : "simulink"; }
std::string_view to_string(TrackingSignal s) {
  return s == TrackingSignal::kMeasured ? "measured" : "estimate";
}
std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kForceLimit: return "force_limit";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kError: return "error";
  }
  return "error";
}
std::optional<Fidelity> parse_fidelity(std::string_view s) {
  if (s == "exact") return Fidelity::kExact;
  if (s == "simulink") return Fidelity::kSimulink;
  return std::nullopt;
}
std::optional<TrackingSignal> parse_tracking_signal(std::string_view s) {
  if (s == "measured") return TrackingSignal::kMeasured;
  if (s == "estimate") return TrackingSignal::kEstimate;
  return std::nullopt;
}

bool SimulationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(divergence_limit_m > 0.0)) return fail("divergence_limit_m must be > 0");
  if (!(noise.displacement_level_m2s >= 0.0) || !std::isfinite(noise.displacement_level_m2s)) {
    return fail("noise displacement level must be finite and >= 0");
  }
  if (!(noise.force_level_N2s >= 0.0) || !std::isfinite(noise.force_level_N2s)) {
    return fail("noise force level must be finite and >= 0");
  }
  return true;
}

namespace {

// Layout of the one continuous-state vector that RK4 integrates.
constexpr std::size_t kStructureOffset = 0;                                   // z, 6 states
constexpr std::size_t kPlantOffset = kStructureOffset + NumericalSubstructure::kNumStates;  // 5
constexpr std::size_t kControllerOffset = kPlantOffset + TransferSystem::kNumStates;

std::span<const double, 6> structure_of(std::span<const double> y) { return y.subspan<kStructureOffset, 6>(); }
std::span<double, 6> structure_of(std::span<double> y) { return y.subspan<kStructureOffset, 6>(); }
std::span<const double, 5> plant_of(std::span<const double> y) { return y.subspan<kPlantOffset, 5>(); }
std::span<double, 5> plant_of(std::span<double> y) { return y.subspan<kPlantOffset, 5>(); }

bool all_finite(std::span<const double> v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

/// Checks what simulate() is given; throws InputError.
void check_run_inputs(const PlantParameters& plant, const Controller& controller, const SimulationOptions& options) {
  std::string why;
  if (!plant.IsValid(&why)) throw InputError(why);
  if (!options.IsValid(&why)) throw InputError("simulation option " + why);
  const int estimate = controller.tracking_estimate_signal();
  const auto n_signals = static_cast<int>(controller.signal_info().size());
  if (options.tracking_signal == TrackingSignal::kEstimate && (estimate < 0 || estimate >= n_signals)) {
    throw InputError("tracking signal 'estimate' asked, but controller '" + controller.name() +
                     "' reports no tracking estimate");
  }
}

/// One run of the loop: the blocks, their states and the values held over the current step.
/// run() is the loop; each step of a tick is one method, in the order they happen.
class LoopRun {
 public:
  LoopRun(const Scenario& scenario, const PlantParameters& plant_parameters, const Controller& controller,
          const SimulationOptions& options)
      : scenario_(scenario),
        controller_(controller),
        options_(options),
        structure_(scenario.structure, plant_parameters),
        plant_(plant_parameters),
        noise_(options.noise_key, options.noise, scenario.dt_s),
        dt_(scenario.dt_s),
        n_(static_cast<std::size_t>(scenario.num_ticks())),
        a2_(plant_.a2_N_per_m()),
        simulink_derivative_(options.fidelity == Fidelity::kSimulink),
        signal_info_(controller.signal_info()),
        estimate_index_(controller.tracking_estimate_signal()),
        y_(kControllerOffset + static_cast<std::size_t>(controller.num_continuous_states()), 0.0),
        xd_(static_cast<std::size_t>(controller.num_discrete_states()), 0.0),
        scratch_(static_cast<std::size_t>(controller.num_continuous_states()), 0.0),
        signal_values_(signal_info_.size(), 0.0),
        workspace_(y_.size()),
        need_signals_(options.record_history || options.tracking_signal == TrackingSignal::kEstimate) {
    controller_.initialize(std::span<double>(y_).subspan(kControllerOffset), xd_);
    // The buffers for the criteria are reused by the runs of a thread: fresh multi-megabyte
    // allocations per run cost more in page faults than the run itself. Every element is written
    // before it is read, so nothing carries over between runs.
    for (auto* v : {&x1_, &x2_, &x3_, &tracking_}) v->resize(n_);
    if (options.record_history) start_history();
  }

  SimulationResult run() {
    try {
      for (k_ = 0; k_ < n_; ++k_) {
        const double t = static_cast<double>(k_) * dt_;
        const ControllerInputs in = measure(t);   // 1. measure at t_k (noise held over the step)
        controller_.update_discrete(in, xc(), xd_);  // 2. discrete parts, from the samples at t_k
        log_tick(in);                             // 3. log tick k
        integrate(in);                            // 4. RK4 over [t_k, t_k+1]
        if (options_.record_history) append_history(t, in.x_m_m, in.f_m_N);
        result_.ticks = static_cast<int>(k_) + 1;
        result_.stop_time_s = t;
        f_fb_N_ = in.f_m_N;  // 5. the force delay: the next step sees this tick's measured force
        if (diverged(t)) return std::move(result_);
      }
    } catch (const std::exception& e) {
      stop(RunStatus::kError, std::string("controller '") + controller_.name() + "' threw: " + e.what());
      return std::move(result_);
    }
    finish();
    return std::move(result_);
  }

 private:
  std::span<const double> xc() const { return std::span<const double>(y_).subspan(kControllerOffset); }

  /// Step 1: x_m and f_m from the states at t_k with the tick's noise; the Simulink derivative's
  /// samples; the target acceleration for the discrete update.
  ControllerInputs measure(double t) {
    n_k_ = noise_.at_tick(k_);
    const std::span<const double> yc(y_);
    const auto p = plant_of(yc);
    const double f_c = plant_.clipped_force(p[TransferSystem::kForce]);
    const double x_m = p[TransferSystem::kDisplacement] + n_k_.displacement_m;
    const double f_m = f_c + n_k_.force_N;
    saturated_ = saturated_ || plant_.at_force_limit(p[TransferSystem::kForce]);
    result_.peak_force_N = std::max(result_.peak_force_N, std::abs(p[TransferSystem::kForce]));
    u_prev_ = u_tick_;
    u_tick_ = a2_ * p[TransferSystem::kDisplacement];
    derivative_tick_ = k_ == 0 ? 0.0 : (u_tick_ - u_prev_) / dt_;
    const double a_d = structure_.accelerations(structure_of(yc), scenario_.a_g_half_steps_mps2[2 * k_], f_fb_N_)(0);
    return ControllerInputs{t, y_[0], y_[3], a_d, x_m, f_m};
  }

  /// Step 3: the signals the criteria need, and the controller's logged signals.
  void log_tick(const ControllerInputs& in) {
    x1_[k_] = y_[0];
    x2_[k_] = y_[1];
    x3_[k_] = y_[2];
    tracking_[k_] = in.x_m_m;
    if (!need_signals_) return;
    controller_.signals(in, xc(), xd_, signal_values_);
    if (estimate_index_ >= 0 && options_.tracking_signal == TrackingSignal::kEstimate) {
      tracking_[k_] = signal_values_[static_cast<std::size_t>(estimate_index_)];
    }
  }

  /// Step 4: RK4 over [t_k, t_k+1]; the last tick only evaluates the command for the log.
  void integrate(const ControllerInputs& in) {
    if (k_ + 1 < n_) {
      rk4_step([this](Rk4Stage stage, std::span<const double> ys, std::span<double> dys) { derivative(stage, ys, dys); },
               dt_, y_, workspace_);
    } else {
      y_gc_tick_ = controller_.evaluate(in, xc(), xd_, scratch_);
    }
  }

  /// dy/dt at one RK4 stage of [t_k, t_k+1]: structure, sensors, controller, plant.
  void derivative(Rk4Stage stage, std::span<const double> ys, std::span<double> dys) {
    const std::size_t half = 2 * k_ + (stage.index == 0 ? 0 : (stage.index == 3 ? 2 : 1));
    const double a_d =
        structure_.derivative(structure_of(ys), scenario_.a_g_half_steps_mps2[half], f_fb_N_, structure_of(dys));
    const auto p = plant_of(ys);
    const double f_c = plant_.clipped_force(p[TransferSystem::kForce]);
    saturated_ = saturated_ || plant_.at_force_limit(p[TransferSystem::kForce]);
    const ControllerInputs in{static_cast<double>(k_) * dt_ + stage.offset_s,
                              ys[kStructureOffset + 0],
                              ys[kStructureOffset + 3],
                              a_d,
                              p[TransferSystem::kDisplacement] + n_k_.displacement_m,
                              f_c + n_k_.force_N};
    const double y_gc = controller_.evaluate(in, ys.subspan(kControllerOffset), xd_, dys.subspan(kControllerOffset));
    if (stage.index == 0) y_gc_tick_ = y_gc;
    double a2_velocity;
    if (!simulink_derivative_) {
      a2_velocity = a2_ * p[TransferSystem::kVelocity];
    } else if (stage.index == 0) {
      a2_velocity = derivative_tick_;
    } else {
      a2_velocity = (a2_ * p[TransferSystem::kDisplacement] - u_tick_) / stage.offset_s;
    }
    plant_.derivative(p, y_gc, a2_velocity, plant_of(dys));
  }

  /// Runaway or non-finite states: stop early and record when.
  bool diverged(double t) {
    const double limit = options_.divergence_limit_m;
    const bool runaway = !(std::abs(y_[0]) < limit && std::abs(y_[1]) < limit && std::abs(y_[2]) < limit &&
                           std::abs(y_[kPlantOffset + TransferSystem::kDisplacement]) < limit &&
                           std::isfinite(y_gc_tick_));
    if (!runaway && ((k_ & 255) != 0 || all_finite(y_))) return false;
    stop(RunStatus::kDiverged,
         "states ran away (|x| >= " + std::to_string(limit) + " m or non-finite) at t = " + std::to_string(t) + " s");
    return true;
  }

  void stop(RunStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
    for (auto& c : result_.criteria.j) c = std::numeric_limits<double>::quiet_NaN();
    result_.force_saturated = saturated_;
  }

  /// After the last tick: status and J1–J9.
  void finish() {
    result_.force_saturated = saturated_;
    result_.status = saturated_ ? RunStatus::kForceLimit : RunStatus::kOk;
    const auto& ref = scenario_.reference.floor_displacement_m;
    auto first = [this](const std::vector<double>& v) { return std::span<const double>(v).first(n_); };
    result_.criteria = compute_criteria({first(x1_), first(tracking_), first(x2_), first(x3_), ref[0], ref[1], ref[2]}, dt_);
    for (double c : result_.criteria.j) {
      if (!std::isfinite(c)) {  // the states were finite: a signal without variance or peak
        stop(RunStatus::kError, "criteria undefined: the target, a reference floor or the tracking signal has zero "
                                "variance or peak (is there any excitation?)");
        break;
      }
    }
  }

  void start_history() {
    auto& h = result_.history.emplace();
    for (auto* v : {&h.t_s, &h.x1_m, &h.x2_m, &h.x3_m, &h.x_m_m, &h.f_m_N, &h.y_gc_m}) v->reserve(n_);
    h.signal_info = signal_info_;
    h.signals.assign(signal_info_.size(), {});
    for (auto& sig : h.signals) sig.reserve(n_);
  }

  void append_history(double t, double x_m, double f_m) {
    auto& h = *result_.history;
    h.t_s.push_back(t);
    h.x1_m.push_back(x1_[k_]);
    h.x2_m.push_back(x2_[k_]);
    h.x3_m.push_back(x3_[k_]);
    h.x_m_m.push_back(x_m);
    h.f_m_N.push_back(f_m);
    h.y_gc_m.push_back(y_gc_tick_);
    for (std::size_t i = 0; i < signal_values_.size(); ++i) h.signals[i].push_back(signal_values_[i]);
  }

  // The run's blocks.
  const Scenario& scenario_;
  const Controller& controller_;
  const SimulationOptions& options_;
  const NumericalSubstructure structure_;
  const TransferSystem plant_;
  const SensorNoise noise_;
  const double dt_;
  const std::size_t n_;  // ticks
  const double a2_;
  const bool simulink_derivative_;
  const std::vector<SignalInfo> signal_info_;
  const int estimate_index_;

  // States: every continuous state in one vector for RK4 (structure, plant, controller), and the
  // controller's discrete states.
  std::vector<double> y_, xd_, scratch_, signal_values_;
  Rk4Workspace workspace_;
  const bool need_signals_;
  static thread_local std::vector<double> x1_, x2_, x3_, tracking_;

  // Values held over the current step [t_k, t_k+1].
  std::size_t k_ = 0;
  SensorNoise::Sample n_k_{0.0, 0.0};
  double f_fb_N_ = 0.0;            // measured force of the previous tick (one-sample delay)
  double u_tick_ = 0.0;            // a2·x(t_k), for the Simulink Derivative block
  double u_prev_ = 0.0;            // a2·x(t_k−1)
  double derivative_tick_ = 0.0;
  double y_gc_tick_ = 0.0;         // command at stage 0, for the log
  bool saturated_ = false;

  SimulationResult result_;
};

thread_local std::vector<double> LoopRun::x1_, LoopRun::x2_, LoopRun::x3_, LoopRun::tracking_;

}  // namespace

SimulationResult simulate(const Scenario& scenario, const PlantParameters& plant_parameters,
                          const Controller& controller, const SimulationOptions& options) {
  check_run_inputs(plant_parameters, controller, options);
  return LoopRun(scenario, plant_parameters, controller, options).run();
}

}  // namespace rths
