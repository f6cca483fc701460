// One run of the virtual RTHS loop: the 1-lane instance of the loop in loop.hpp (read that file
// to follow a tick): the built-in laws directly, compiled with the batched kernel for each
// instruction set (single_run.hpp), any other Controller through its interface.
#include "rths/simulation/simulation.hpp"

#include <cmath>
#include <exception>
#include <mutex>
#include <string>

#include "rths/error.hpp"
#include "rths/simulation/batch.hpp"
#include "simulation/laws.hpp"
#include "simulation/loop.hpp"
#include "simulation/single_run.hpp"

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
std::string margin_basis_text(std::uint8_t basis) {
  if (basis == margin_basis::kUnknown) return "unknown";
  if (basis == margin_basis::kExact) return "exact";
  std::string out;
  const auto add = [&](const char* word) { out += out.empty() ? word : std::string("+") + word; };  // no comma: a CSV field
  // A non-smooth law is linearised too: the word says the more telling of the two.
  if ((basis & margin_basis::kNonSmooth) != 0) {
    add("non-smooth");
  } else if ((basis & margin_basis::kLinearised) != 0) {
    add("linearised");
  }
  if ((basis & margin_basis::kFrozen) != 0) add("frozen");
  return out;
}

double graded_margin(double peak, double limit, std::size_t ticks_done, std::size_t ticks) {
  if (ticks_done < ticks) return -1.0 - static_cast<double>(ticks - ticks_done) / static_cast<double>(ticks);
  if (!(peak == peak)) return 0.0;  // NaN: counts as reaching the limit
  if (peak <= limit) return 1.0 - peak / limit;
  return limit / peak - 1.0;  // beyond the limit: in (−1, 0), continuous and smooth at the limit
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

/// Checks what simulate() is given; throws InputError. That includes RTHS_SIMD_TARGET: the run's
/// noise is dispatched vector code (SensorNoise::at_ticks), and a bad value found inside the loop
/// would be recorded as the controller's error.
void check_run_inputs(const PlantParameters& plant, const Controller& controller, const SimulationOptions& options) {
  std::string why;
  if (!plant.IsValid(&why)) throw InputError(why);
  loop::check_options(controller, options);
  simd_target_in_use();
}

}  // namespace

namespace {

SimulationResult simulate_loop(const Scenario& scenario, const PlantParameters& plant_parameters,
                               const Controller& controller, const SimulationOptions& options) {
  check_run_inputs(plant_parameters, controller, options);
  loop::check_loop_step(controller, scenario);
  const std::span<const PlantParameters> plant(&plant_parameters, 1);
  const std::span<const NoiseKey> key(&options.noise_key, 1);
  // The built-in laws without a virtual call per stage, in the best instruction set (the
  // batched kernel's dispatch); any other controller through its interface.
  SimulationResult result;
  if (simulate_built_in(scenario, plant_parameters, controller, options, result)) return result;
  const loop::ControllerLaw law(controller);
  const auto* serial = dynamic_cast<const OneRunAtATime*>(&controller);
  if (!serial) return std::move(loop::Loop<double, loop::ControllerLaw>(scenario, plant, key, law, options).run()[0]);
  const std::lock_guard<std::mutex> one_at_a_time(serial->run_mutex());
  serial->begin_run();
  struct EndRun {
    const OneRunAtATime* controller;
    ~EndRun() { controller->end_run(); }
  } end_run{serial};
  return std::move(loop::Loop<double, loop::ControllerLaw>(scenario, plant, key, law, options).run()[0]);
}

}  // namespace

SimulationResult simulate(const Scenario& scenario, const PlantParameters& plant_parameters,
                          const Controller& controller, const SimulationOptions& options) {
  return simulate_loop(scenario, plant_parameters, controller, options);
}

}  // namespace rths
