// The virtual RTHS loop (docs/model.md §4), written once for any lane type L
// (rths/numerics/lanes.hpp): L = double is one run (`simulate()`); L = Lanes<W> is W runs of
// the same controller, case and motion on W plants with their own noise (the batched kernel).
// Every lane computes exactly what the run alone computes: the same operations in the same
// order, IEEE double, no fused multiply-add (the library builds with -ffp-contract=off).
//
// Read Loop::run() top to bottom to follow a tick: measure → discrete update → log → RK4 →
// force delay → divergence; derivative() is one RK4 stage: structure, sensors, controller, plant.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <new>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/core.h>

#include "rths/control/controller.hpp"
#include "rths/error.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/plant/sensor_noise.hpp"
#include "rths/plant/transfer_system.hpp"
#include "rths/simulation/criteria.hpp"
#include "rths/numerics/lane_array.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/numerics/rk4.hpp"
#include "rths/simulation/simulation.hpp"
#include "simulation/criteria_lanes.hpp"
#include "simulation/laws.hpp"
#include "simulation/noise_cache.hpp"

namespace rths::loop {

// Layout of the one continuous-state vector that RK4 integrates.
inline constexpr std::size_t kStructureOffset = 0;                                            // z, 6
inline constexpr std::size_t kPlantOffset = kStructureOffset + NumericalSubstructure::kNumStates;  // 5
inline constexpr std::size_t kControllerOffset = kPlantOffset + TransferSystem::kNumStates;

/// Checks the options of a run (or of every run of a batch): valid, and a tracking estimate only
/// from a controller that reports one. Throws InputError.
inline void check_options(const Controller& controller, const SimulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("simulation option " + why);
  const int estimate = controller.tracking_estimate_signal();
  const auto n_signals = static_cast<int>(controller.signal_info().size());
  if (options.tracking_signal == TrackingSignal::kEstimate && (estimate < 0 || estimate >= n_signals)) {
    throw InputError("tracking signal 'estimate' asked, but controller '" + controller.name() +
                     "' reports no tracking estimate");
  }
}

/// Throws InputError when the controller was built for another loop step than the scenario's
/// (BuiltForLoopStep; controllers that do not say are not checked).
inline void check_loop_step(const Controller& controller, const Scenario& scenario) {
  const auto* built = dynamic_cast<const BuiltForLoopStep*>(&controller);
  if (built && built->built_for_dt_s() != scenario.dt_s) {
    throw InputError(fmt::format("controller '{}' was built for a loop step of {} s, but the scenario's step is {} s: "
                                 "build it with ControllerContext{{.dt_s = {}}}",
                                 controller.name(), built->built_for_dt_s(), scenario.dt_s, scenario.dt_s));
  }
}

/// The sensor noise's random bits, lane by lane: Random123's Philox 4×32 (tick_words of
/// sensor_noise.hpp; the reference of every other form, such as the batched kernel's vector
/// Philox).
struct ScalarPhilox {
  /// words0[j][i], words1[j][i] = tick_words(seed[i], stream[i], k0 + j) (angle, radius), j < count.
  template <std::size_t W>
  static void generate(const std::uint64_t* seed, const std::uint64_t* stream, std::uint64_t k0, std::size_t count,
                       std::uint64_t (*words0)[W], std::uint64_t (*words1)[W]) {
    for (std::size_t i = 0; i < W; ++i) {
      for (std::size_t j = 0; j < count; ++j) {
        const TickWords words = tick_words(seed[i], stream[i], k0 + j);
        words0[j][i] = words.angle;
        words1[j][i] = words.radius;
      }
    }
  }

  /// words0[j], words1[j] = tick_words(seed, stream, k0 + j), j < count: one run's consecutive
  /// ticks.
  static void generate_ticks(std::uint64_t seed, std::uint64_t stream, std::uint64_t k0, std::size_t count,
                             std::uint64_t* words0, std::uint64_t* words1) {
    for (std::size_t j = 0; j < count; ++j) {
      const TickWords words = tick_words(seed, stream, k0 + j);
      words0[j] = words.angle;
      words1[j] = words.radius;
    }
  }
};

/// One run's (or one lane's) outcome while the loop runs.
struct LaneOutcome {
  bool active = true;  ///< still simulating
  SimulationResult result;
};

/// Philox: where the noise's random bits come from (ScalarPhilox, or a vector form computing the
/// same words).
template <class L, class Law, class Philox = ScalarPhilox>
class Loop {
 public:
  static constexpr std::size_t W = LaneCount<L>::value;
  /// The size of the state vector when the law fixes it at compile time (the built-in
  /// controllers: RK4's stages then live in registers), else std::dynamic_extent.
  static constexpr std::size_t kStates = Law::kFixedContinuousStates == std::dynamic_extent
                                             ? std::dynamic_extent
                                             : kControllerOffset + Law::kFixedContinuousStates;
  using StateVector = std::conditional_t<kStates == std::dynamic_extent, LaneArray<L>, std::array<L, kStates>>;

  /// plants and noise_keys: one per lane (a shorter list repeats its first entry in the other
  /// lanes, whose results are then to be ignored). The options' noise key is not used.
  RTHS_INLINE Loop(const Scenario& scenario, std::span<const PlantParameters> plants, std::span<const NoiseKey> noise_keys,
       const Law& law, const SimulationOptions& options)
      : scenario_(scenario),
        law_(law),
        options_(options),
        structure_(scenario.structure, plants),
        plant_(plants),
        dt_(scenario.dt_s),
        n_(static_cast<std::size_t>(scenario.num_ticks())),
        a2_(plant_.a2_N_per_m()),
        simulink_derivative_(options.fidelity == Fidelity::kSimulink),
        n_xc_(static_cast<std::size_t>(law.num_continuous_states())),
        y_(make_states(kControllerOffset + n_xc_)),
        xd_(static_cast<std::size_t>(law.num_discrete_states())),
        scratch_(n_xc_),
        workspace_(kStates == std::dynamic_extent ? y_.size() : 0),
        criteria_(n_, scenario.reference.floor_displacement_m(0).data(), scenario.reference.floor_displacement_m(1).data(),
                  scenario.reference.floor_displacement_m(2).data()) {
    for (std::size_t i = 0; i < W; ++i) {
      noise_.emplace_back(noise_keys[i < noise_keys.size() ? i : 0], options.noise, dt_);
      noise_seed_[i] = noise_.back().seed();
      noise_stream_[i] = noise_.back().stream();
    }
    if constexpr (W > 1) {
      NoiseCache* cache = lent_noise_cache();
      if (cache && noise_[0].enabled()) {
        noise_slot_ = &cache->slot_for(noise_seed_, noise_stream_, noise_[0].displacement_sigma_m(),
                                       noise_[0].force_sigma_N(), n_);
      }
    }
    if (scenario.reference.num_ticks() != n_) {
      throw std::invalid_argument("criteria: the reference response does not match the ticks");
    }
    for (std::size_t i = 0; i < W; ++i) {
      const int d = plants[i < plants.size() ? i : 0].command_delay_ticks(dt_);
      delay_ticks_[i] = static_cast<std::size_t>(d);
      if (delay_ticks_[i] > max_delay_ticks_) max_delay_ticks_ = delay_ticks_[i];
    }
    if (max_delay_ticks_ > 0) delay_ring_ = LaneArray<L>(kRk4Stages * max_delay_ticks_);
    initialize_controller();
    if constexpr (W == 1) {
      if (options.record_history) start_history();
    }
  }

  /// Runs to the end (or until every lane has stopped); one result per lane.
  RTHS_INLINE std::array<SimulationResult, W> run() {
    try {
      for (k_ = 0; k_ < n_; ++k_) {
        const double t = static_cast<double>(k_) * dt_;
        const LaneInputs<L> in = measure(t);  // 1. measure at t_k (noise held over the step)
        law_.update_discrete(in, xc(), xd_);  // 2. discrete parts, from the samples at t_k
        log_tick(in);                         // 3. log tick k
        integrate(in);                        // 4. RK4 over [t_k, t_k+1]
        if constexpr (W == 1) {
          if (options_.record_history) append_history(t, in);
        }
        f_fb_N_ = in.f_m_N;  // 5. the force delay: the next step sees this tick's measured force
        ticks_done_ = k_ + 1;
        if (stop_diverged(t)) break;
      }
    } catch (const ControllerError& e) {  // the controller's own code (laws.hpp names it)
      stop_active_lanes(e.what());
    } catch (const std::bad_alloc&) {
      stop_active_lanes("out of memory while simulating (controller '" + law_.name() + "')");
    } catch (const std::exception& e) {  // the loop's own (e.g. the noise's instruction-set dispatch)
      stop_active_lanes(std::string("the simulation loop failed: ") + e.what());
    }
    finish();
    std::array<SimulationResult, W> out;
    for (std::size_t i = 0; i < W; ++i) out[i] = std::move(lanes_[i].result);
    return out;
  }

 private:
  using Mask = decltype(L(0.0) < L(0.0));

  /// dy/dt at a stage, for rk4_step (a named functor, so that it is always inlined too).
  struct StageDerivative {
    Loop* loop;
    RTHS_INLINE void operator()(Rk4Stage stage, std::span<const L> ys, std::span<L> dys) const {
      loop->derivative(stage, ys, dys);
    }
  };

  RTHS_INLINE static StateVector make_states(std::size_t n) {
    if constexpr (kStates == std::dynamic_extent) {
      return StateVector(n);
    } else {
      if (n != kStates) {
        throw std::logic_error("loop: the controller has " + std::to_string(n - kControllerOffset) +
                               " continuous states, its law " + std::to_string(kStates - kControllerOffset));
      }
      StateVector y;
      y.fill(L(0.0));
      return y;
    }
  }

  RTHS_INLINE std::span<const L> xc() const { return std::span<const L>(y_).subspan(kControllerOffset); }
  RTHS_INLINE static std::span<const L, 6> structure_of(std::span<const L> y) { return y.template subspan<kStructureOffset, 6>(); }
  RTHS_INLINE static std::span<L, 6> structure_of(std::span<L> y) { return y.template subspan<kStructureOffset, 6>(); }
  RTHS_INLINE static std::span<const L, 5> plant_of(std::span<const L> y) { return y.template subspan<kPlantOffset, 5>(); }
  RTHS_INLINE static std::span<L, 5> plant_of(std::span<L> y) { return y.template subspan<kPlantOffset, 5>(); }

  RTHS_INLINE void initialize_controller() {
    if constexpr (W == 1) {
      law_.initialize(std::span<double>(y_).subspan(kControllerOffset), xd_);
    } else {  // every lane starts from the controller's one initial state
      std::vector<double> xc0(n_xc_, 0.0), xd0(xd_.size(), 0.0);
      law_.initialize_scalar(xc0, xd0);
      for (std::size_t i = 0; i < n_xc_; ++i) y_[kControllerOffset + i] = L(xc0[i]);
      for (std::size_t i = 0; i < xd0.size(); ++i) xd_[i] = L(xd0[i]);
    }
  }

  /// Step 1: x_m and f_m from the states at t_k with the tick's noise; the Simulink derivative's
  /// samples; the target acceleration for the discrete update.
  RTHS_INLINE LaneInputs<L> measure(double t) {
    if (noise_[0].enabled()) {  // every lane has the options of the batch
      const std::size_t j = k_ % kNoiseBlock;
      if (j == 0) fill_noise_block();
      n_x_ = block_x_[j];
      n_f_ = block_f_[j];
    }
    const std::span<const L> yc(y_);
    const auto p = plant_of(yc);
    const L f_c = plant_.clipped_force(p[TransferSystem::kForce]);
    const L x_m = p[TransferSystem::kDisplacement] + n_x_;
    const L f_m = f_c + n_f_;
    peak_force_N_ = larger_of(peak_force_N_, abs_of(p[TransferSystem::kForce]));
    if (simulink_derivative_) {  // only Simulink's Derivative block reads these (a division a tick)
      u_prev_ = u_tick_;
      u_tick_ = a2_ * p[TransferSystem::kDisplacement];
      derivative_tick_ = k_ == 0 ? L(0.0) : (u_tick_ - u_prev_) / dt_;
    }
    const L a_d = structure_.acceleration(0, structure_of(yc), scenario_.a_g_half_steps_mps2[2 * k_], f_fb_N_);
    return LaneInputs<L>{t, y_[0], y_[3], a_d, x_m, f_m};
  }

  /// The sensor noise of ticks k_ .. k_ + kNoiseBlock − 1, all lanes (block_x_, block_f_). A
  /// batch's loop with a slot of a lent NoiseCache reads it there when an earlier loop of the
  /// same lanes generated it, else generates it there; without a slot, into the block's buffers.
  /// Generating: each lane's Philox words of its own stream, then the transform of
  /// SensorNoise::at_tick on all lanes at once (the same operations on the same values as tick by
  /// tick; computed ahead so that neither the random numbers nor the transform's long chain of
  /// operations wait on the loop's states). One run (W = 1) computes its block's ticks side by
  /// side instead (SensorNoise::at_ticks).
  RTHS_INLINE void fill_noise_block() {
    const std::size_t count = n_ - k_ < kNoiseBlock ? n_ - k_ : kNoiseBlock;
    auto& b = noise_block_;
    if constexpr (W == 1) {  // one run: its ticks side by side in the lanes of vector code
      static_assert(kNoiseBlock <= SensorNoise::kMaxTicksAtOnce, "at_ticks computes at most kMaxTicksAtOnce ticks");
      static_assert(sizeof(b.x) / sizeof(b.x[0]) >= SensorNoise::kMaxTicksAtOnce, "at_ticks writes kMaxTicksAtOnce values");
      noise_[0].at_ticks(k_, count, b.x, b.f);
      block_x_ = b.x;
      block_f_ = b.f;
    } else {
      L* x = b.x;
      L* f = b.f;
      if (noise_slot_) {
        x = reinterpret_cast<L*>(noise_slot_->displacement_m()) + k_;  // lanes values a tick: one L
        f = reinterpret_cast<L*>(noise_slot_->force_N()) + k_;
      }
      block_x_ = x;
      block_f_ = f;
      if (noise_slot_ && k_ + count <= noise_slot_->filled()) return;  // an earlier loop of these lanes generated it
      Philox::template generate<W>(noise_seed_.data(), noise_stream_.data(), k_, count, b.words0, b.words1);
      const double sigma_x = noise_[0].displacement_sigma_m(), sigma_f = noise_[0].force_sigma_N();
      for (std::size_t j = 0; j < count; ++j) {
        L angle, radius;
        uniforms_of_words<L>(load_words<L>(b.words0[j]), load_words<L>(b.words1[j]), angle, radius);
        L nx = L(0.0), nf = L(0.0);
        box_muller(angle, radius, nx, nf);
        x[j] = sigma_x * nx;
        f[j] = sigma_f * nf;
      }
      if (noise_slot_ && k_ == noise_slot_->filled()) noise_slot_->set_filled(k_ + count);
    }
  }

  /// Step 3: the signals the criteria need, to the criteria (and, for one run with its history,
  /// the tick's floors and the controller's logged signals).
  RTHS_INLINE void log_tick(const LaneInputs<L>& in) {
    if constexpr (W == 1) {
      if (options_.record_history) {
        history_signals_ = law_.signals(in, xc(), xd_);
        history_floors_m_ = {y_[0], y_[1], y_[2]};
      }
    }
    L tracking = in.x_m_m;
    if (options_.tracking_signal == TrackingSignal::kEstimate) tracking = law_.tracking_estimate(in, xc(), xd_);
    criteria_.add_tick(y_[0], tracking, y_[1], y_[2]);
  }

  /// Step 4: RK4 over [t_k, t_k+1]; the last tick only evaluates the command for the log.
  RTHS_INLINE void integrate(const LaneInputs<L>& in) {
    if (k_ + 1 < n_) {
      if constexpr (kStates == std::dynamic_extent) {
        rk4_step<L>(StageDerivative{this}, dt_, std::span<L>(y_), workspace_);
      } else {
        rk4_step<L, kStates>(StageDerivative{this}, dt_, std::span<L, kStates>(y_));
      }
    } else {
      y_gc_tick_ = law_.evaluate(in, xc(), xd_, scratch_);
    }
    peak_command_m_ = larger_of(peak_command_m_, abs_of(y_gc_tick_));
  }

  /// dy/dt at one RK4 stage of [t_k, t_k+1]: structure, sensors, controller, plant.
  RTHS_INLINE void derivative(Rk4Stage stage, std::span<const L> ys, std::span<L> dys) {
    const std::size_t half = 2 * k_ + (stage.index == 0 ? 0 : (stage.index == 3 ? 2 : 1));
    const L a_d = structure_.derivative(structure_of(ys), scenario_.a_g_half_steps_mps2[half], f_fb_N_, structure_of(dys));
    const auto p = plant_of(ys);
    const L f_c = plant_.clipped_force(p[TransferSystem::kForce]);
    // Stage 0's state is the tick's, whose force measure() has taken into the peak.
    if (stage.index != 0) stage_peak_force_N_ = larger_of(stage_peak_force_N_, abs_of(p[TransferSystem::kForce]));
    const LaneInputs<L> in{static_cast<double>(k_) * dt_ + stage.offset_s,
                           ys[kStructureOffset + 0],
                           ys[kStructureOffset + 3],
                           a_d,
                           p[TransferSystem::kDisplacement] + n_x_,
                           f_c + n_f_};
    const L y_gc = law_.evaluate(in, ys.subspan(kControllerOffset), xd_, dys.subspan(kControllerOffset));
    if (stage.index == 0) y_gc_tick_ = y_gc;
    const L y_plant = max_delay_ticks_ == 0 ? y_gc : delayed_command(stage.index, y_gc);
    L a2_velocity;
    if (!simulink_derivative_) {
      a2_velocity = a2_ * p[TransferSystem::kVelocity];
    } else if (stage.index == 0) {
      a2_velocity = derivative_tick_;
    } else {
      a2_velocity = (a2_ * p[TransferSystem::kDisplacement] - u_tick_) / stage.offset_s;
    }
    plant_.derivative(p, y_plant, a2_velocity, plant_of(dys));
  }

  /// The command the plant sees at this stage with the plants' added command delays
  /// (PlantParameters::command_delay_ms): each lane's command of the same stage command_delay
  /// ticks earlier, 0 before the run had produced one. Reads the ring before this stage's
  /// command takes its slot, so a lane with the longest delay reads the slot it then overwrites.
  RTHS_INLINE L delayed_command(int stage, const L& y_gc) {
    L out = y_gc;
    const auto s = static_cast<std::size_t>(stage);
    for (std::size_t i = 0; i < W; ++i) {
      const std::size_t d = delay_ticks_[i];
      if (d == 0) continue;
      const double v = k_ >= d ? lane_of(delay_ring_[((k_ - d) % max_delay_ticks_) * kRk4Stages + s], i) : 0.0;
      set_lane(out, i, v);
    }
    delay_ring_[(k_ % max_delay_ticks_) * kRk4Stages + s] = y_gc;
    return out;
  }

  /// Runaway or non-finite states: stops each lane that ran away at this tick (recording when);
  /// true when no lane is left running.
  RTHS_INLINE bool stop_diverged(double t) {
    const double limit = options_.divergence_limit_m;
    // Each |v| < limit and the command finite, in one comparison: the largest |v| (larger_of may
    // skip a NaN; an inf never passes the test) plus the sum of the values' v − v, which is 0, or
    // NaN when any of them is NaN or inf (no overflow), below the limit.
    const L& x = y_[kPlantOffset + TransferSystem::kDisplacement];
    const L largest = larger_of(larger_of(abs_of(y_[0]), abs_of(y_[1])), larger_of(abs_of(y_[2]), abs_of(x)));
    const L zero = (((y_[0] - y_[0]) + (y_[1] - y_[1])) + ((y_[2] - y_[2]) + (x - x))) + (y_gc_tick_ - y_gc_tick_);
    const Mask within = largest + zero < limit;
    Mask ok = within;
    if ((k_ & 255) == 0) {
      for (const L& v : y_) ok = ok && is_finite(v);
    }
    if (!any_of(!ok)) return false;  // nothing ran away (some lane is still running, or the loop had ended)
    bool any_active = false;
    for (std::size_t i = 0; i < W; ++i) {
      LaneOutcome& lane = lanes_[i];
      if (!lane.active) continue;
      if (!lane_of(ok, i)) {
        stop(lane, RunStatus::kDiverged,
             "states ran away (|x| >= " + std::to_string(limit) + " m or non-finite) at t = " + std::to_string(t) + " s");
      }
      any_active = any_active || lane.active;
    }
    return !any_active;
  }

  /// Ends every lane still running with status kError and `message`.
  void stop_active_lanes(const std::string& message) {
    for (auto& lane : lanes_) {
      if (lane.active) stop(lane, RunStatus::kError, message);
    }
  }

  /// Ends a lane: its status and message, and what it had reached (ticks done, the last tick's
  /// time, force limit, peak force).
  RTHS_INLINE void stop(LaneOutcome& lane, RunStatus status, std::string message) {
    const auto i = static_cast<std::size_t>(&lane - lanes_.data());
    record_progress(lane.result, i);
    lane.active = false;
    lane.result.status = status;
    lane.result.message = std::move(message);
    for (auto& c : lane.result.criteria.j) c = std::numeric_limits<double>::quiet_NaN();
  }

  RTHS_INLINE void record_progress(SimulationResult& r, std::size_t i) const {
    r.ticks = static_cast<int>(ticks_done_);
    r.stop_time_s = ticks_done_ > 0 ? static_cast<double>(ticks_done_ - 1) * dt_ : 0.0;
    // |f| ≥ limit at some tick or stage (NaN forces never reach the limit, and larger_of skips them).
    const L peak_force_N = larger_of(peak_force_N_, stage_peak_force_N_);
    r.force_saturated = lane_of(plant_.at_force_limit(peak_force_N), i);
    r.peak_force_N = lane_of(peak_force_N_, i);
    r.peak_command_m = lane_of(peak_command_m_, i);
    r.force_margin = graded_margin(lane_of(peak_force_N, i), lane_of(plant_.force_limit_N(), i), ticks_done_, n_);
    r.command_margin = graded_margin(r.peak_command_m, kCommandRange_m, ticks_done_, n_);
  }

  /// After the last tick: status and J1–J9 of every lane still running.
  RTHS_INLINE void finish() {
    bool any_active = false;
    for (const auto& lane : lanes_) any_active = any_active || lane.active;
    if (!any_active) return;
    criteria::require_enough_samples(n_);
    const auto criteria = criteria_.finish(dt_);
    for (std::size_t i = 0; i < W; ++i) {
      LaneOutcome& lane = lanes_[i];
      if (!lane.active) continue;
      lane.active = false;
      SimulationResult& r = lane.result;
      record_progress(r, i);
      r.status = r.force_saturated ? RunStatus::kForceLimit : RunStatus::kOk;
      r.criteria = criteria[i];
      for (double c : r.criteria.j) {
        if (!std::isfinite(c)) {  // the states were finite: a signal without variance or peak
          lane.active = true;
          stop(lane, RunStatus::kError, "criteria undefined: the target, a reference floor or the tracking signal has "
                                        "zero variance or peak (is there any excitation?)");
          break;
        }
      }
    }
  }

  void start_history() {
    auto& h = lanes_[0].result.history.emplace();
    for (auto* v : {&h.t_s, &h.x1_m, &h.x2_m, &h.x3_m, &h.x_m_m, &h.f_m_N, &h.y_gc_m}) v->reserve(n_);
    h.signal_info = law_.signal_info();
    h.signals.assign(h.signal_info.size(), {});
    for (auto& sig : h.signals) sig.reserve(n_);
  }

  void append_history(double t, const LaneInputs<double>& in) {
    auto& h = *lanes_[0].result.history;
    h.t_s.push_back(t);
    h.x1_m.push_back(history_floors_m_[0]);
    h.x2_m.push_back(history_floors_m_[1]);
    h.x3_m.push_back(history_floors_m_[2]);
    h.x_m_m.push_back(in.x_m_m);
    h.f_m_N.push_back(in.f_m_N);
    h.y_gc_m.push_back(y_gc_tick_);
    // The controller's signals of tick k, as logged before RK4 (log_tick).
    const auto& values = history_signals_;
    for (std::size_t s = 0; s < values.size(); ++s) h.signals[s].push_back(values[s]);
  }


  // The run's blocks.
  const Scenario& scenario_;
  const Law& law_;
  const SimulationOptions& options_;
  const StructureDynamics<L> structure_;
  const BasicTransferSystem<L> plant_;
  std::vector<SensorNoise> noise_;
  const double dt_;
  const std::size_t n_;  // ticks
  const L a2_;
  const bool simulink_derivative_;
  const std::size_t n_xc_;

  // States: every continuous state in one vector for RK4 (structure, plant, controller), and the
  // controller's discrete states.
  StateVector y_;
  LaneArray<L> xd_, scratch_;
  BasicRk4Workspace<L> workspace_;  // for a state vector sized at run time
  std::vector<double> history_signals_;
  std::array<double, 3> history_floors_m_{};  // x1–x3 of the tick, as logged (one run's history)
  criteria::RunCriteria<L> criteria_;         // J1–J9, block by block as the ticks come

  // Values held over the current step [t_k, t_k+1].
  std::size_t k_ = 0;
  std::size_t ticks_done_ = 0;  // ticks completed, for the lanes that stop
  L n_x_ = L(0.0), n_f_ = L(0.0);  // the tick's sensor noise, m and N
  static constexpr std::size_t kNoiseBlock = 64;  // ticks of noise computed ahead
  // SensorNoise::at_ticks (one run) writes whole vectors, kMaxTicksAtOnce values whatever the
  // count asked: one run's buffers hold that many even for a smaller block.
  static constexpr std::size_t kNoiseValues =
      W == 1 && SensorNoise::kMaxTicksAtOnce > kNoiseBlock ? SensorNoise::kMaxTicksAtOnce : kNoiseBlock;
  std::array<std::uint64_t, W> noise_seed_{}, noise_stream_{};  // each lane's Philox key and stream
  struct NoiseBlock {
    alignas(sizeof(L)) std::uint64_t words0[kNoiseBlock][W];  // Philox's words, per tick and lane
    alignas(sizeof(L)) std::uint64_t words1[kNoiseBlock][W];
    L x[kNoiseValues], f[kNoiseValues];  // displacement noise (m) and force noise (N), without a cache's slot
  } noise_block_;
  NoiseCache::Slot* noise_slot_ = nullptr;  // a batch's noise for the whole record, when a cache is lent (noise_cache.hpp)
  const L* block_x_ = nullptr;  // the current block's displacement noise (m), one value per tick
  const L* block_f_ = nullptr;  // and force noise (N)
  L f_fb_N_ = L(0.0);              // measured force of the previous tick (one-sample delay)
  static constexpr std::size_t kRk4Stages = 4;
  std::array<std::size_t, W> delay_ticks_{};  // each lane's command delay, ticks
  std::size_t max_delay_ticks_ = 0;           // the largest of them (0: no delay, no ring)
  LaneArray<L> delay_ring_;                   // commands of the last max_delay_ticks_ ticks, 4 stages each
  L u_tick_ = L(0.0);              // a2·x(t_k), for the Simulink Derivative block
  L u_prev_ = L(0.0);              // a2·x(t_k−1)
  L derivative_tick_ = L(0.0);
  L y_gc_tick_ = L(0.0);           // command at stage 0, for the log
  L peak_force_N_ = L(0.0);        // max |f| at the ticks
  L stage_peak_force_N_ = L(0.0);  // max |f| at RK4's stages 1–3 (the force limit is reached when max |f| ≥ limit)
  L peak_command_m_ = L(0.0);      // max |y_gc| at the ticks

  std::array<LaneOutcome, W> lanes_{};
};

}  // namespace rths::loop
