// Writes one run's time histories to an HDF5 file (`rths simulate --history`). Layout
// (docs/history-format.md): datasets at the root, one value per tick, each with "units" and
// "description" attributes; the controller's signals under /controller; the run's settings,
// status and J1–J9 as root attributes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

/// What identifies the run, stored as root attributes.
struct RunMetadata {
  std::string controller;
  std::string case_name;
  std::string motion;
  double intensity = 0.0;
  Fidelity fidelity = Fidelity::kExact;
  TrackingSignal tracking_signal = TrackingSignal::kMeasured;
  NoiseKey noise_key;
  PlantParameters plant;
};

/// Writes to a temporary file beside `path` and renames it into place, so that a failure
/// never leaves a partial file at `path`. `result.history` must be present. Throws
/// std::runtime_error naming the path on failure.
void write_history_file(const std::filesystem::path& path, const Scenario& scenario,
                        const SimulationResult& result, const RunMetadata& metadata);

}  // namespace rths
