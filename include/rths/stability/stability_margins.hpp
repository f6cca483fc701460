// Stability margins of a linearised loop (docs/model.md §13): how fast its slowest mode decays,
// its least-damped mode, and the smallest added command delay that destabilises it.
#pragma once

#include <limits>
#include <string>

#include "rths/simulation/run_record.hpp"
#include "rths/stability/linearised_loop.hpp"

namespace rths {

struct StabilityOptions {
  /// Also compute delay_margin_ms (a frequency sweep of the open loop; several times the cost).
  bool delay_margin = true;
  /// Points of the sweep's base grid over (0, π] rad a tick, log-spaced, before refinement (>= 16).
  int sweep_points = 128;

  bool IsValid(std::string* why) const;
};

struct StabilityMargins {
  /// −ln(ρ)/dt with ρ the spectral radius of the closed one-tick map, 1/s: the slowest mode's
  /// decay rate; ≤ 0 is unstable.
  double stability_margin_per_s = 0.0;
  /// The slowest mode's (the spectral radius's eigenvalue) frequency, Hz (0 for a real mode;
  /// the Nyquist frequency for a negative real one).
  double dominant_frequency_Hz = 0.0;
  /// The least-damped mode (smallest damping ratio ζ = −Re(s)/|s|, s = ln(λ)/dt, over the
  /// non-zero eigenvalues): its frequency |Im s|/2π, Hz, and ζ (negative: growing).
  double least_damped_frequency_Hz = 0.0;
  double least_damped_damping_ratio = 0.0;
  /// The smallest pure delay added to the command (between the controller and the D/A
  /// converter), beyond the plant's own command_delay_ms, at which the linearised loop has a mode
  /// on the unit circle, ms: 0 for a loop
  /// already unstable, +inf when no delay up to PlantParameters::kMaxCommandDelay_ms does; NaN
  /// when not computed. Found where an eigenvalue of the open loop's frequency response G(e^jθ)
  /// has modulus 1, as arg(μ)/θ ticks, to 1e-9 tick in θ's refinement.
  double delay_margin_ms = std::numeric_limits<double>::quiet_NaN();
  /// The frequency of the mode that crosses at the delay margin, Hz (NaN when none).
  double delay_crossing_frequency_Hz = std::numeric_limits<double>::quiet_NaN();
};

/// The margins of `loop`. Never throws for numerical trouble: a map with non-finite entries gives
/// stability_margin_per_s = −inf and the other values NaN.
StabilityMargins stability_margins(const LinearisedLoop& loop, const StabilityOptions& options = {});

/// The margins of a run's plant, controller and case into `run` (stability_margin_per_s,
/// delay_margin_ms), as every campaign run and `rths simulate` record them after the run; NaN where the analysis
/// fails (the controller throws, no rest state, an invalid plant). Never throws.
void record_stability_margins(const StructureCase& structure, double dt_s, const PlantParameters& plant,
                              const Controller& controller, Fidelity fidelity, RunRecord& run) noexcept;

/// The spectral radius of the closed loop with `delay_ticks` whole ticks of command delay added to
/// the plant's own (the map with the delay line's states, closed_with_delay), for checking
/// delay_margin_ms exactly.
double spectral_radius_with_delay(const LinearisedLoop& loop, int delay_ticks);

}  // namespace rths
