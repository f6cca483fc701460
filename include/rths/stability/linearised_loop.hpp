// The linearised virtual RTHS loop of one plant (docs/model.md §13): the one-tick map of the
// whole closed loop about its rest state, composed exactly as the simulation's tick
// (src/simulation/loop.hpp): measure, the controller's discrete update, RK4 over the step with
// the samples held, the one-sample force delay. Left out: the converters' quantisation and
// saturation (the controller is idealised, LinearisableController), the force limit's clip and
// stop, the sensor noise and the excitation.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rths/control/controller.hpp"
#include "rths/model/structure_case.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

/// How the map's columns are formed.
enum class LinearisationMethod {
  kAuto,              ///< superposition for a linear law (LinearisableController::linear_law), else differences
  kSuperposition,     ///< column j = tick(e_j) − tick(0): exact for a linear law, wrong for another
  kFiniteDifference,  ///< two-sided differences about the rest state, with a one-sided check
};

struct LinearisationOptions {
  LinearisationMethod method = LinearisationMethod::kAuto;
  /// The loop's fidelity (the Simulink Derivative block adds a state), as in SimulationOptions.
  Fidelity fidelity = Fidelity::kExact;
  /// Finite differences: state j is perturbed by step · max(|s_j|, 1e-3) in its own unit (> 0).
  double step = 1e-6;
  /// Finite differences: a column whose one-sided differences disagree by more than this
  /// (relative to the column's size) marks the law as not smooth at rest in that state (> 0).
  double smoothness_tolerance = 1e-4;
  /// The rest state: at most this many Newton steps on tick(s) = s (> 0).
  int max_rest_iterations = 20;

  /// False, with `why` naming the field and its value, when a value is out of range.
  bool IsValid(std::string* why) const;
};

/// The linear loop opened at the plant's command input: with s the state and c the commands the
/// plant sees at the four RK4 stages of the step, o the controller's commands at those stages,
///   s_{k+1} = A s_k + B c_k,   o_k = C s_k + D c_k,
/// and the closed loop s_{k+1} = closed s_k: without command delay closed = A + B (I − D)⁻¹ C;
/// with the plant's command delay of d ticks (c_k = o_{k−d}) the state gains the delay line's
/// values (closed_with_delay).
/// State vector: the structure's 6 (x1..x3, their velocities; m, m/s), the plant's 5 (q, q', f,
/// x, x'), the controller's continuous states, its discrete states, the delayed force f_fb (N),
/// and with the Simulink fidelity a2·x of the previous tick (N/s).
struct LinearisedLoop {
  Eigen::MatrixXd A, B, C, D, closed;
  double dt_s = 0.0;                     ///< the map's step, s
  int delay_ticks = 0;                   ///< the plant's own command delay, whole ticks (in `closed`)
  std::vector<std::string> state_names;  ///< one per state, e.g. "x1", "plant.f", "controller.xd[3]"
  Eigen::VectorXd rest_state;            ///< the state the map is about
  bool exact = false;                    ///< built by superposition (a linear law)
  bool frozen = false;                   ///< adaptive parameters held at their initial values (LinearisableController::frozen_adaptation)
  /// States in which the law is not smooth at rest (finite differences only): one-sided columns
  /// that disagree, e.g. SMC's |x̂2| terms. The two-sided column is used.
  std::vector<std::string> non_smooth_states;
  /// The loop's constants: states whose row of the map is e_j and which no command changes (a
  /// parameter or a counter a controller keeps in its state). Each is an eigenvalue 1 that
  /// neither grows nor decays; the margins leave them out.
  std::vector<int> constant_states;
  /// True when the controller's four stage commands are one held value (a discrete
  /// controller): the delay analysis is then single-input.
  bool held_command = false;

  int num_states() const { return static_cast<int>(A.rows()); }
};

/// How `loop`'s margins are obtained (margin_basis flags): exact for a map by superposition, else
/// linearised, non-smooth where the differences found a kink at rest; frozen as loop.frozen.
std::uint8_t margin_basis_of(const LinearisedLoop& loop);

/// The closed one-tick map with d whole ticks of command delay (c_k = o_{k−d}): the state
/// [s; o_{k−1}; …; o_{k−d}], each o the four stage commands (one value for a held command).
Eigen::MatrixXd closed_with_delay(const LinearisedLoop& loop, int delay_ticks);

/// Linearises the loop of `plant` (its force limit is not part of the map; its command delay is,
/// in `closed`)
/// under `controller` on `structure` at loop step dt_s. Throws InputError for an invalid plant
/// or options, and ControllerError-like std::runtime_error naming the controller when its code
/// throws or no rest state is found.
LinearisedLoop linearise_loop(const StructureCase& structure, double dt_s, const PlantParameters& plant,
                              const Controller& controller, const LinearisationOptions& options = {});

}  // namespace rths
