// One virtual RTHS run (docs/model.md §4): numerical substructure, transfer system and controller
// integrated together by RK4 at the loop rate, then J1–J9.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/huge_page_allocator.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/plant/sensor_noise.hpp"
#include "rths/simulation/criteria.hpp"
#include "rths/simulation/run_record.hpp"
#include "rths/simulation/scenario.hpp"

namespace rths {

/// How the actuator's a2·x' term is formed.
enum class Fidelity {
  kExact,     ///< from the specimen velocity state (default)
  kSimulink,  ///< as the reference Simulink model's Derivative block (needed for published numbers)
};

/// Which signal J1–J5 compare with the target.
enum class TrackingSignal {
  kMeasured,  ///< x_m (default)
  kEstimate,  ///< the controller's tracking estimate (Controller::tracking_estimate_signal)
};

std::string_view to_string(Fidelity f);
std::string_view to_string(TrackingSignal s);
/// Parse "exact"/"simulink" and "measured"/"estimate"; std::nullopt otherwise.
std::optional<Fidelity> parse_fidelity(std::string_view s);
std::optional<TrackingSignal> parse_tracking_signal(std::string_view s);

struct SimulationOptions {
  Fidelity fidelity = Fidelity::kExact;
  TrackingSignal tracking_signal = TrackingSignal::kMeasured;
  SensorNoiseOptions noise;   ///< noise levels (the benchmark's by default)
  NoiseKey noise_key;         ///< which noise realisation
  /// A run whose floor or specimen displacement exceeds this is stopped as diverged, m (> 0).
  double divergence_limit_m = 1.0;
  /// Keep the time histories in the result (costs memory: ~8 doubles per tick).
  bool record_history = false;

  /// False, with `why` naming the field, when a value is out of range.
  bool IsValid(std::string* why) const;
};

/// Per-tick time histories of one run (only when SimulationOptions::record_history).
/// One value per tick of each signal; TickSeries (rths/huge_page_allocator.hpp) is a
/// std::vector<double> on huge pages: copy into a std::vector with assign(begin, end).
struct TimeHistory {
  TickSeries t_s;
  TickSeries x1_m, x2_m, x3_m;          ///< numerical substructure floors
  TickSeries x_m_m;                     ///< measured specimen displacement
  TickSeries f_m_N;                     ///< measured specimen force
  TickSeries y_gc_m;                    ///< actuator command
  std::vector<SignalInfo> signal_info;  ///< the controller's logged signals ...
  std::vector<TickSeries> signals;      ///< ... and their values, signal-major
};

/// A run's record (status, J1–J9, ...) and, when asked, its time histories.
struct SimulationResult : RunRecord {
  int ticks = 0;  ///< ticks simulated
  std::optional<TimeHistory> history;
};

/// Runs the loop of docs/model.md §4 for `scenario` on the transfer system `plant` with
/// `controller`. Never throws for numerical trouble or controller exceptions: they come back as
/// kDiverged / kError with a message. Throws InputError for invalid plant or options (checked
/// before running).
SimulationResult simulate(const Scenario& scenario, const PlantParameters& plant,
                          const Controller& controller, const SimulationOptions& options);

}  // namespace rths
