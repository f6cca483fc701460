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

}  // namespace

SimulationResult simulate(const Scenario& scenario, const PlantParameters& plant_parameters,
                          const Controller& controller, const SimulationOptions& options) {
  std::string why;
  if (!plant_parameters.IsValid(&why)) throw InputError(why);
  if (!options.IsValid(&why)) throw InputError("simulation option " + why);
  const std::vector<SignalInfo> signal_info = controller.signal_info();
  const int estimate_index = controller.tracking_estimate_signal();
  if (options.tracking_signal == TrackingSignal::kEstimate &&
      (estimate_index < 0 || estimate_index >= static_cast<int>(signal_info.size()))) {
    throw InputError("tracking signal 'estimate' asked, but controller '" + controller.name() +
                     "' reports no tracking estimate");
  }

  const double dt = scenario.dt_s;
  const int n_ticks = scenario.num_ticks();
  const auto& a_g = scenario.a_g_half_steps_mps2;
  const NumericalSubstructure structure(scenario.structure, plant_parameters);
  const TransferSystem plant(plant_parameters);
  const SensorNoise noise(options.noise_key, options.noise, dt);
  const bool simulink_derivative = options.fidelity == Fidelity::kSimulink;
  const double a2 = plant.a2_N_per_m();

  const std::size_t n_xc = static_cast<std::size_t>(controller.num_continuous_states());
  const std::size_t n_xd = static_cast<std::size_t>(controller.num_discrete_states());
  std::vector<double> y(kControllerOffset + n_xc, 0.0);  // all continuous states, at rest
  std::vector<double> xd(n_xd, 0.0);
  std::vector<double> scratch(n_xc, 0.0);
  std::vector<double> signal_values(signal_info.size(), 0.0);
  controller.initialize(std::span<double>(y).subspan(kControllerOffset), xd);
  Rk4Workspace workspace(y.size());

  // Signals every run keeps for the criteria. The buffers are reused by the runs of a thread:
  // fresh multi-megabyte allocations per run cost more in page faults than the run itself.
  // Every element is written before it is read, so nothing carries over between runs.
  const auto n = static_cast<std::size_t>(n_ticks);
  thread_local std::vector<double> x1, x2, x3, tracking;
  for (auto* v : {&x1, &x2, &x3, &tracking}) v->resize(n);
  const bool need_signals = options.record_history || options.tracking_signal == TrackingSignal::kEstimate;

  SimulationResult result;
  if (options.record_history) {
    auto& h = result.history.emplace();
    for (auto* v : {&h.t_s, &h.x1_m, &h.x2_m, &h.x3_m, &h.x_m_m, &h.f_m_N, &h.y_gc_m}) v->reserve(n);
    h.signal_info = signal_info;
    h.signals.assign(signal_info.size(), {});
    for (auto& s : h.signals) s.reserve(n);
  }

  // Values held over the current step [t_k, t_k+1].
  std::size_t k = 0;
  SensorNoise::Sample n_k{0.0, 0.0};
  double f_fb_N = 0.0;         // measured force of the previous tick (one-sample delay)
  double u_tick = 0.0;         // a2·x(t_k), for the Simulink Derivative block
  double u_prev = 0.0;         // a2·x(t_k−1)
  double derivative_tick = 0.0;
  double y_gc_tick = 0.0;      // command at stage 0, for the log
  bool saturated = false;

  // dy/dt at one RK4 stage of [t_k, t_k+1].
  auto derivative = [&](Rk4Stage stage, std::span<const double> ys, std::span<double> dys) {
    const std::size_t half = 2 * k + (stage.index == 0 ? 0 : (stage.index == 3 ? 2 : 1));
    const double a_d = structure.derivative(structure_of(ys), a_g[half], f_fb_N, structure_of(dys));
    const auto p = plant_of(ys);
    const double f_c = plant.clipped_force(p[TransferSystem::kForce]);
    saturated = saturated || plant.at_force_limit(p[TransferSystem::kForce]);
    const ControllerInputs in{static_cast<double>(k) * dt + stage.offset_s,
                              ys[kStructureOffset + 0],
                              ys[kStructureOffset + 3],
                              a_d,
                              p[TransferSystem::kDisplacement] + n_k.displacement_m,
                              f_c + n_k.force_N};
    const double y_gc = controller.evaluate(in, ys.subspan(kControllerOffset), xd,
                                            dys.subspan(kControllerOffset));
    if (stage.index == 0) y_gc_tick = y_gc;
    double a2_velocity;
    if (!simulink_derivative) {
      a2_velocity = a2 * p[TransferSystem::kVelocity];
    } else if (stage.index == 0) {
      a2_velocity = derivative_tick;
    } else {
      a2_velocity = (a2 * p[TransferSystem::kDisplacement] - u_tick) / stage.offset_s;
    }
    plant.derivative(p, y_gc, a2_velocity, plant_of(dys));
  };

  auto stop = [&](RunStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    for (auto& c : result.criteria.j) c = std::numeric_limits<double>::quiet_NaN();
  };

  try {
    for (k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      // 1. Measure at t_k (noise held over the step).
      n_k = noise.at_tick(k);
      const std::span<const double> yc(y);
      const auto p = plant_of(yc);
      const double f_c = plant.clipped_force(p[TransferSystem::kForce]);
      const double x_m = p[TransferSystem::kDisplacement] + n_k.displacement_m;
      const double f_m = f_c + n_k.force_N;
      saturated = saturated || plant.at_force_limit(p[TransferSystem::kForce]);
      result.peak_force_N = std::max(result.peak_force_N, std::abs(p[TransferSystem::kForce]));
      u_prev = u_tick;
      u_tick = a2 * p[TransferSystem::kDisplacement];
      derivative_tick = k == 0 ? 0.0 : (u_tick - u_prev) / dt;

      // 2. Discrete controller parts from the samples at t_k.
      const double a_d = structure.accelerations(structure_of(yc), a_g[2 * k], f_fb_N)(0);
      const ControllerInputs in{t, y[0], y[3], a_d, x_m, f_m};
      const auto xc = yc.subspan(kControllerOffset);
      controller.update_discrete(in, xc, xd);

      // 3. Log tick k.
      x1[k] = y[0];
      x2[k] = y[1];
      x3[k] = y[2];
      tracking[k] = x_m;
      if (need_signals) {
        controller.signals(in, xc, xd, signal_values);
        if (estimate_index >= 0 && options.tracking_signal == TrackingSignal::kEstimate) {
          tracking[k] = signal_values[static_cast<std::size_t>(estimate_index)];
        }
      }

      // 4. Integrate over [t_k, t_k+1] (the last tick only evaluates the command for the log).
      if (k + 1 < n) {
        rk4_step(derivative, dt, y, workspace);
      } else {
        y_gc_tick = controller.evaluate(in, xc, xd, scratch);
      }
      if (options.record_history) {
        auto& h = *result.history;
        h.t_s.push_back(t);
        h.x1_m.push_back(x1[k]);
        h.x2_m.push_back(x2[k]);
        h.x3_m.push_back(x3[k]);
        h.x_m_m.push_back(x_m);
        h.f_m_N.push_back(f_m);
        h.y_gc_m.push_back(y_gc_tick);
        for (std::size_t s = 0; s < signal_values.size(); ++s) h.signals[s].push_back(signal_values[s]);
      }
      result.ticks = static_cast<int>(k) + 1;
      result.stop_time_s = t;

      // 5. The force delay: the next step sees this tick's measured force.
      f_fb_N = f_m;

      // Runaway or non-finite states: stop early, record when.
      const double limit = options.divergence_limit_m;
      const bool runaway = !(std::abs(y[0]) < limit && std::abs(y[1]) < limit && std::abs(y[2]) < limit &&
                             std::abs(y[kPlantOffset + TransferSystem::kDisplacement]) < limit &&
                             std::isfinite(y_gc_tick));
      if (runaway || ((k & 255) == 0 && !all_finite(y))) {
        stop(RunStatus::kDiverged, "states ran away (|x| >= " + std::to_string(limit) +
                                       " m or non-finite) at t = " + std::to_string(t) + " s");
        result.force_saturated = saturated;
        return result;
      }
    }
  } catch (const std::exception& e) {
    stop(RunStatus::kError, std::string("controller '") + controller.name() + "' threw: " + e.what());
    result.force_saturated = saturated;
    return result;
  }

  result.force_saturated = saturated;
  result.status = saturated ? RunStatus::kForceLimit : RunStatus::kOk;
  const auto& ref = scenario.reference.floor_displacement_m;
  result.criteria = compute_criteria({std::span<const double>(x1).first(n), std::span<const double>(tracking).first(n),
                                      std::span<const double>(x2).first(n), std::span<const double>(x3).first(n),
                                      ref[0], ref[1], ref[2]},
                                     dt);
  for (double c : result.criteria.j) {
    if (!std::isfinite(c)) {  // the states were finite: a signal without variance or peak
      stop(RunStatus::kError, "criteria undefined: the target, a reference floor or the tracking signal has zero "
                              "variance or peak (is there any excitation?)");
      break;
    }
  }
  return result;
}

}  // namespace rths
