// The controller abstraction: how a tracking controller of the transfer system plugs into the
// virtual RTHS loop (docs/model.md §4). PI-P and SMC are built on exactly this interface.
#pragma once

#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "rths/plant/plant_parameters.hpp"
#include "rths/types.hpp"

namespace rths {

/// What a controller sees at one evaluation (a tick, or an RK4 stage inside a step).
/// Targets come from the numerical substructure at the evaluation time; measurements carry the
/// noise of the current tick k, held over the step. So at an RK4 stage, x_m = x(stage) + n_x,k.
struct ControllerInputs {
  double t_s;       ///< evaluation time, s (t_k, t_k + dt/2 or t_k + dt)
  double x_d_m;     ///< target displacement: numerical substructure x1, m
  double v_d_mps;   ///< target velocity x1', m/s
  double a_d_mps2;  ///< target acceleration x1'' relative to the ground, m/s²
  double x_m_m;     ///< measured specimen displacement, m
  double f_m_N;     ///< measured specimen force (after the actuator's limit), N
};

/// ControllerInputs of W runs at once (a batch of the kernel, rths/numerics/lanes.hpp): the time
/// is common, each lane holds its run's signals. LaneInputs<double> is one run.
template <class L>
struct LaneInputs {
  double t_s;   ///< evaluation time, s
  L x_d_m;      ///< target displacement, m
  L v_d_mps;    ///< target velocity, m/s
  L a_d_mps2;   ///< target acceleration, m/s²
  L x_m_m;      ///< measured specimen displacement, m
  L f_m_N;      ///< measured specimen force, N
};

inline ControllerInputs to_controller_inputs(const LaneInputs<double>& in) {
  return {in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
}
inline LaneInputs<double> to_lane_inputs(const ControllerInputs& in) {
  return {in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
}

/// What a controller knows when it is built: the loop step and the nominal plant.
/// A controller must not use the sampled (perturbed) plant: in a real test it is unknown.
struct ControllerContext {
  double dt_s = kDt_s;              ///< loop step, s (1/4096 for the benchmark)
  PlantParameters nominal_plant{};  ///< the benchmark's nominal transfer system
};

/// The loop step a controller was built for, from the controllers rths builds itself (PI-P,
/// SMC, blocks, and the wrapper of every loaded plug-in): simulate() and simulate_batch()
/// refuse a scenario whose step differs, since discretised filters and sampled blocks would
/// otherwise run at the wrong rate. Not part of the plug-in ABI: plug-ins never implement it
/// (their wrapper does), so Controller's layout is unchanged.
class BuiltForLoopStep {
 public:
  virtual ~BuiltForLoopStep() = default;
  /// The context's dt_s the controller was built with, s.
  virtual double built_for_dt_s() const = 0;
};

/// A controller whose runs must not overlap: simulate() holds run_mutex() for the whole of each
/// of its runs, so they go one at a time while other controllers' runs go on in parallel. A
/// controller written in Python says so: each tick takes the interpreter's lock, and two of its
/// runs at once would hand that lock back and forth every tick, slower than one after the other.
/// Like BuiltForLoopStep, not part of the plug-in ABI.
class OneRunAtATime {
 public:
  virtual ~OneRunAtATime() = default;
  virtual std::mutex& run_mutex() const = 0;
  /// Called by simulate() on the run's thread once it holds run_mutex(), and end_run() when the
  /// run is over (also when it throws): what a run needs on its thread (a Python controller: the
  /// thread's Python thread state, made once per run rather than once per tick).
  virtual void begin_run() const {}
  virtual void end_run() const {}
};

class Controller;

/// What the linear stability analysis (rths/stability/linearised_loop.hpp) asks of a controller
/// beyond its law: whether the law is linear once idealised, and the idealised controller. A
/// controller that does not say is analysed as it is, by finite differences. Like
/// BuiltForLoopStep, not part of the plug-in ABI.
class LinearisableController {
 public:
  virtual ~LinearisableController() = default;
  /// True when the idealised controller's law is linear in its inputs and states (PI-P, blocks
  /// without saturation): its map is then exact, by superposition.
  virtual bool linear_law() const = 0;
  /// The same controller with what the analysis leaves out removed: converters without
  /// quantisation and saturation (range 1e300, resolution 2⁻⁶⁰: below a double's precision for
  /// any signal above 1e-2 of the perturbations' scale), saturation blocks without limits.
  virtual std::unique_ptr<Controller> idealised() const = 0;
  /// The ticks after which the law repeats itself (a blocks diagram sampling every 4 ticks: 4).
  /// The one-tick analysis needs 1: a law that is periodic over more ticks is refused.
  virtual long long period_ticks() const { return 1; }
  /// True when idealised() holds adaptive parameters at their initial values (AMB, ASMC): the
  /// margins are then those of the frozen loop (margin_basis::kFrozen), not of the adapting one.
  virtual bool frozen_adaptation() const { return false; }
};

/// One signal a controller reports for the time histories (logged once per tick).
struct SignalInfo {
  std::string name;         ///< HDF5 dataset name: lowercase, digits, '_' (e.g. "x_hat1")
  std::string unit;         ///< e.g. "m", "m/s", "1"
  std::string description;  ///< one line
};

/// A tracking controller: produces the actuator command y_gc (m).
///
/// State lives outside the object: the loop owns a continuous-state vector xc (integrated with
/// the structure and the plant by the same RK4) and a discrete-state vector xd (changed only by
/// update_discrete). All methods are const, so one controller object may serve many runs on
/// many threads at once.
///
/// Timing contract, per tick k (t_k = k·dt):
///  1. update_discrete(inputs at t_k, xc(t_k), xd): a discrete controller computes its new
///     discrete state, including any held output, from the samples at t_k.
///  2. signals(inputs at t_k, xc(t_k), xd as just updated) fills the logged signals for tick k,
///     before the step is integrated.
///  3. evaluate(...) at the four RK4 stages of [t_k, t_k+1] (times t_k, t_k + dt/2 twice,
///     t_k + dt): returns y_gc at that stage and writes dxc/dt. A purely discrete controller
///     returns its held output from xd and has no continuous states.
class Controller {
 public:
  virtual ~Controller() = default;

  /// Short identifier, e.g. "pi-p" or "smc".
  virtual std::string name() const = 0;

  /// Sizes of xc and xd; constant over the object's life.
  virtual int num_continuous_states() const { return 0; }
  virtual int num_discrete_states() const { return 0; }

  /// Initial states at t = 0; the loop passes spans of the sizes above, zero-filled.
  virtual void initialize(std::span<double> xc, std::span<double> xd) const {
    (void)xc;
    (void)xd;
  }

  /// Step 1 of the timing contract. Default: no discrete part.
  virtual void update_discrete(const ControllerInputs& in, std::span<const double> xc,
                               std::span<double> xd) const {
    (void)in;
    (void)xc;
    (void)xd;
  }

  /// Step 3: the command y_gc (m) at this evaluation; writes the derivative of xc into dxc
  /// (same size as xc).
  virtual double evaluate(const ControllerInputs& in, std::span<const double> xc,
                          std::span<const double> xd, std::span<double> dxc) const = 0;

  /// The extra signals this controller logs (default none).
  virtual std::vector<SignalInfo> signal_info() const { return {}; }

  /// Step 2: values of signal_info()'s signals at tick k, into `out` (same size).
  virtual void signals(const ControllerInputs& in, std::span<const double> xc,
                       std::span<const double> xd, std::span<double> out) const {
    (void)in;
    (void)xc;
    (void)xd;
    (void)out;
  }

  /// Index into signal_info() of the controller's estimate of the specimen displacement (m),
  /// which J1–J5 may use instead of x_m when the study asks; -1 when there is none.
  virtual int tracking_estimate_signal() const { return -1; }
};

}  // namespace rths
