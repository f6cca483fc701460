#include "rths/stability/linearised_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/plant/transfer_system.hpp"
#include "rths/numerics/rk4.hpp"
#include "simulation/laws.hpp"

namespace rths {

bool LinearisationOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (!(std::isfinite(step) && step > 0.0 && step < 1.0)) return fail(fmt::format("step = {}: expected 0 < step < 1", step));
  if (!(std::isfinite(smoothness_tolerance) && smoothness_tolerance > 0.0)) {
    return fail(fmt::format("smoothness_tolerance = {}: expected > 0", smoothness_tolerance));
  }
  if (max_rest_iterations < 1) return fail(fmt::format("max_rest_iterations = {}: expected >= 1", max_rest_iterations));
  return true;
}

namespace {

constexpr std::size_t kStructureStates = NumericalSubstructure::kNumStates;  // 6
constexpr std::size_t kPlantOffset = kStructureStates;
constexpr std::size_t kControllerOffset = kPlantOffset + TransferSystem::kNumStates;
constexpr int kStages = 4;

/// One tick of the loop as a map of its state vector (LinearisedLoop's order), opened at the
/// plant's command: the interface the linearisation perturbs, one virtual call a tick.
class TickMap {
 public:
  virtual ~TickMap() = default;
  virtual std::size_t num_states() const = 0;
  /// The state the controller starts from, with the structure and the plant at rest.
  virtual Eigen::VectorXd initial_state() const = 0;
  /// s → s_next; o: the controller's command at the four stages; c: the command the plant sees
  /// at each stage, or nullptr for the closed loop (c = o).
  virtual void step(const Eigen::VectorXd& s, const double* c, Eigen::VectorXd& s_next, double* o) = 0;
  virtual std::vector<std::string> state_names() const = 0;
};

/// One tick of the loop without excitation, noise, force clip or stop, opened at the plant's
/// command: the operations of Loop::run's tick (src/simulation/loop.hpp) in the same order, with
/// the controller's law as the loop runs it (laws.hpp: a built-in type's without a virtual call
/// per RK4 stage, the same bits as its virtual interface).
template <class Law>
class LinearTick final : public TickMap {
 public:
  LinearTick(const StructureCase& structure, double dt_s, const PlantParameters& plant, Law law, Fidelity fidelity)
      : plant_params_(unlimited(plant)),
        structure_(structure, std::span<const PlantParameters>(&plant_params_, 1)),
        plant_(plant_params_),
        law_(std::move(law)),
        dt_(dt_s),
        simulink_(fidelity == Fidelity::kSimulink),
        n_xc_(static_cast<std::size_t>(law_.num_continuous_states())),
        n_xd_(static_cast<std::size_t>(law_.num_discrete_states())),
        y_(kControllerOffset + n_xc_),
        xd_(n_xd_),
        work_(kControllerOffset + n_xc_) {}

  std::size_t num_states() const override { return y_.size() + n_xd_ + 1 + (simulink_ ? 1 : 0); }
  std::size_t xd_offset() const { return y_.size(); }
  std::size_t force_offset() const { return y_.size() + n_xd_; }

  Eigen::VectorXd initial_state() const override {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_states()));
    std::vector<double> xc(n_xc_, 0.0), xd(n_xd_, 0.0);
    law_.initialize(xc, xd);
    for (std::size_t i = 0; i < n_xc_; ++i) s(static_cast<Eigen::Index>(kControllerOffset + i)) = xc[i];
    for (std::size_t i = 0; i < n_xd_; ++i) s(static_cast<Eigen::Index>(xd_offset() + i)) = xd[i];
    return s;
  }

  void step(const Eigen::VectorXd& s, const double* c, Eigen::VectorXd& s_next, double* o) override {
    for (std::size_t i = 0; i < y_.size(); ++i) y_[i] = s(static_cast<Eigen::Index>(i));
    for (std::size_t i = 0; i < n_xd_; ++i) xd_[i] = s(static_cast<Eigen::Index>(xd_offset() + i));
    f_fb_ = s(static_cast<Eigen::Index>(force_offset()));
    // 1. measure (Loop::measure, without noise; the force is not clipped)
    const std::span<const double> yc(y_);
    const double f = yc[kPlantOffset + TransferSystem::kForce];
    const double x = yc[kPlantOffset + TransferSystem::kDisplacement];
    if (simulink_) {
      const double u_prev = s(static_cast<Eigen::Index>(force_offset() + 1));
      u_tick_ = plant_.a2_N_per_m() * x;
      derivative_tick_ = (u_tick_ - u_prev) / dt_;
    }
    const double a_d = structure_.acceleration(0, yc.subspan<0, kStructureStates>(), 0.0, f_fb_);
    const LaneInputs<double> in{0.0, y_[0], y_[3], a_d, x, f};
    // 2. the discrete parts
    law_.update_discrete(in, std::span<const double>(y_).subspan(kControllerOffset), xd_);
    // 4. RK4 over the step
    c_ = c;
    o_ = o;
    rk4_step(
        [this](Rk4Stage stage, std::span<const double> ys, std::span<double> dys) { derivative(stage, ys, dys); }, dt_,
        std::span<double>(y_), work_);
    s_next.resize(s.size());
    for (std::size_t i = 0; i < y_.size(); ++i) s_next(static_cast<Eigen::Index>(i)) = y_[i];
    for (std::size_t i = 0; i < n_xd_; ++i) s_next(static_cast<Eigen::Index>(xd_offset() + i)) = xd_[i];
    // 5. the force delay: the next step sees this tick's measured force
    s_next(static_cast<Eigen::Index>(force_offset())) = f;
    if (simulink_) s_next(static_cast<Eigen::Index>(force_offset() + 1)) = u_tick_;
  }

  std::vector<std::string> state_names() const override {
    std::vector<std::string> n = {"x1", "x2", "x3", "v1", "v2", "v3", "plant.q", "plant.q_rate", "plant.f", "plant.x",
                                  "plant.x_rate"};
    for (std::size_t i = 0; i < n_xc_; ++i) n.push_back(fmt::format("controller.xc[{}]", i));
    for (std::size_t i = 0; i < n_xd_; ++i) n.push_back(fmt::format("controller.xd[{}]", i));
    n.push_back("f_fb");
    if (simulink_) n.push_back("simulink.a2x_prev");
    return n;
  }

 private:
  static PlantParameters unlimited(PlantParameters p) {
    p.force_limit_N = std::numeric_limits<double>::infinity();
    return p;
  }

  /// Loop::derivative at one stage, with a_g = 0 and no noise.
  void derivative(Rk4Stage stage, std::span<const double> ys, std::span<double> dys) {
    const double a_d = structure_.derivative(ys.subspan<0, kStructureStates>(), 0.0, f_fb_,
                                             dys.subspan<0, kStructureStates>());
    const auto p = ys.subspan<kPlantOffset, TransferSystem::kNumStates>();
    const LaneInputs<double> in{stage.offset_s, ys[0], ys[3], a_d, p[TransferSystem::kDisplacement],
                                p[TransferSystem::kForce]};
    const double y_gc =
        law_.evaluate(in, ys.subspan(kControllerOffset), xd_, dys.subspan(kControllerOffset));
    o_[stage.index] = y_gc;
    const double command = c_ ? c_[stage.index] : y_gc;
    double a2_velocity;
    if (!simulink_) {
      a2_velocity = plant_.a2_N_per_m() * p[TransferSystem::kVelocity];
    } else if (stage.index == 0) {
      a2_velocity = derivative_tick_;
    } else {
      a2_velocity = (plant_.a2_N_per_m() * p[TransferSystem::kDisplacement] - u_tick_) / stage.offset_s;
    }
    plant_.derivative(p, command, a2_velocity, dys.subspan<kPlantOffset, TransferSystem::kNumStates>());
  }

  PlantParameters plant_params_;
  StructureDynamics<double> structure_;
  TransferSystem plant_;
  Law law_;
  double dt_;
  bool simulink_;
  std::size_t n_xc_, n_xd_;
  std::vector<double> y_, xd_;
  Rk4Workspace work_;
  double f_fb_ = 0.0, u_tick_ = 0.0, derivative_tick_ = 0.0;
  const double* c_ = nullptr;
  double* o_ = nullptr;
};

/// True for a state whose row of the map is e_j (it keeps its value, or adds a constant, whatever
/// the others do): a constant of the loop, such as a parameter or a tick counter a controller keeps
/// in its state.
/// The diagonal entry is 1 to 1e-6 (a difference quotient of s + 1 rounds at that level), the
/// others 0 to 1e-12.
bool is_constant_row(const Eigen::MatrixXd& map, Eigen::Index j) {
  for (Eigen::Index k = 0; k < map.cols(); ++k) {
    if (std::abs(map(j, k) - (k == j ? 1.0 : 0.0)) > (k == j ? 1e-6 : 1e-12)) return false;
  }
  return true;
}

/// The closed tick's Jacobian at s by forward differences, given next = tick(s): accurate to the
/// step's relative size, which is all Newton's chord steps need (the map itself is two-sided).
Eigen::MatrixXd closed_jacobian(TickMap& tick, const Eigen::VectorXd& s, const Eigen::VectorXd& next,
                                const LinearisationOptions& options) {
  const auto n = s.size();
  Eigen::MatrixXd J(n, n);
  Eigen::VectorXd sp = s, plus;
  double o[kStages];
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = options.step * std::max(std::abs(s(j)), 1e-3);
    sp(j) = s(j) + h;
    tick.step(sp, nullptr, plus, o);
    J.col(j) = (plus - next) / (sp(j) - s(j));
    sp(j) = s(j);
  }
  return J;
}

/// The closed tick's fixed point near the controller's initial state, by Newton's chord steps:
/// the Jacobian of the first step is kept while each step shrinks the residual fourfold, and
/// formed anew where one does not (a linear law's rest is its initial state, found in no step).
/// The loop's constants (is_constant_row) keep their initial values and are not asked to rest.
Eigen::VectorXd rest_state(TickMap& tick, const LinearisationOptions& options, const std::string& name) {
  Eigen::VectorXd s = tick.initial_state(), next;
  double o[kStages];
  const auto n = s.size();
  std::vector<Eigen::Index> moving;  // the states Newton solves for (known after the first Jacobian)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  double previous = std::numeric_limits<double>::infinity();
  bool have_jacobian = false;
  for (int it = 0;; ++it) {
    tick.step(s, nullptr, next, o);
    const Eigen::VectorXd residual = next - s;
    if (!residual.allFinite()) throw std::runtime_error("controller '" + name + "': the rest state is not finite");
    const double scale = 1e-3 + s.cwiseAbs().maxCoeff();
    double largest = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const bool counts = !have_jacobian || std::find(moving.begin(), moving.end(), j) != moving.end();
      if (counts) largest = std::max(largest, std::abs(residual(j)));
    }
    if (largest <= 1e-14 * scale) return s;
    if (it == options.max_rest_iterations) {
      throw std::runtime_error(fmt::format("controller '{}': no rest state of the loop after {} Newton steps "
                                           "(largest change {:.3g})",
                                           name, it, largest));
    }
    if (!have_jacobian || largest > 0.25 * previous) {
      have_jacobian = true;
      const Eigen::MatrixXd J = closed_jacobian(tick, s, next, options);
      moving.clear();
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!is_constant_row(J, j)) moving.push_back(j);
      }
      const auto m = static_cast<Eigen::Index>(moving.size());
      Eigen::MatrixXd a(m, m);
      for (Eigen::Index i = 0; i < m; ++i) {
        for (Eigen::Index k = 0; k < m; ++k) {
          a(i, k) = (i == k ? 1.0 : 0.0) - J(moving[static_cast<std::size_t>(i)], moving[static_cast<std::size_t>(k)]);
        }
      }
      lu.compute(a);
    }
    previous = largest;
    const auto m = static_cast<Eigen::Index>(moving.size());
    Eigen::VectorXd r(m);
    for (Eigen::Index i = 0; i < m; ++i) r(i) = residual(moving[static_cast<std::size_t>(i)]);
    const Eigen::VectorXd step = lu.solve(r);
    for (Eigen::Index i = 0; i < m; ++i) s(moving[static_cast<std::size_t>(i)]) += step(i);
  }
}

/// The columns of [A; C] (states) and [B; D] (stage commands) by superposition or by differences.
void fill_maps(TickMap& tick, const Eigen::VectorXd& rest, const LinearisationOptions& options, bool exact,
               LinearisedLoop& out) {
  const auto n = rest.size();
  out.A.resize(n, n);
  out.B.resize(n, kStages);
  out.C.resize(kStages, n);
  out.D.resize(kStages, kStages);
  double o0[kStages], op[kStages], om[kStages], c0[kStages], cp[kStages], cm[kStages];
  Eigen::VectorXd base, plus, minus, sp = rest, sm = rest, col(n);
  tick.step(rest, nullptr, base, o0);  // the closed tick: the commands c0 = o0 it feeds the plant
  for (int i = 0; i < kStages; ++i) c0[i] = cp[i] = cm[i] = o0[i];
  const auto name_of = [&](Eigen::Index j) { return out.state_names[static_cast<std::size_t>(j)]; };
  // Column j of the state map: the state perturbed in j (j < n) or the stage command j − n.
  for (Eigen::Index j = 0; j < n + kStages; ++j) {
    const bool is_state = j < n;
    const double scale = is_state ? std::max(std::abs(rest(j)), 1e-3) : std::max(std::abs(c0[j - n]), 1e-3);
    const double h = exact ? 1.0 : options.step * scale;
    if (is_state) {
      sp(j) += h;
      sm(j) -= h;
    } else {
      cp[j - n] += h;
      cm[j - n] -= h;
    }
    tick.step(sp, cp, plus, op);
    double ocol[kStages];
    if (exact) {
      col = plus - base;
      for (int i = 0; i < kStages; ++i) ocol[i] = op[i] - o0[i];
    } else {
      tick.step(sm, cm, minus, om);
      col = (plus - minus) / (2.0 * h);
      for (int i = 0; i < kStages; ++i) ocol[i] = (op[i] - om[i]) / (2.0 * h);
      // One-sided differences against the two-sided column: a kink at rest.
      double size = col.cwiseAbs().maxCoeff(), gap = 0.0;
      for (int i = 0; i < kStages; ++i) size = std::max(size, std::abs(ocol[i]));
      for (Eigen::Index i = 0; i < n; ++i) gap = std::max(gap, std::abs((plus(i) - base(i)) - (base(i) - minus(i))) / h);
      for (int i = 0; i < kStages; ++i) gap = std::max(gap, std::abs((op[i] - o0[i]) - (o0[i] - om[i])) / h);
      if (gap > options.smoothness_tolerance * std::max(size, 1e-300) && size > 0.0) {
        out.non_smooth_states.push_back(is_state ? name_of(j) : fmt::format("command stage {}", j - n));
      }
    }
    if (is_state) {
      out.A.col(j) = col;
      for (int i = 0; i < kStages; ++i) out.C(i, j) = ocol[i];
      sp(j) = sm(j) = rest(j);
    } else {
      out.B.col(j - n) = col;
      for (int i = 0; i < kStages; ++i) out.D(i, j - n) = ocol[i];
      cp[j - n] = cm[j - n] = c0[j - n];
    }
  }
}

/// The tick of `controller`'s loop, with its fast law when it is a built-in type.
std::unique_ptr<TickMap> make_tick(const StructureCase& structure, double dt_s, const PlantParameters& plant,
                                   const Controller& controller, Fidelity fidelity) {
  std::unique_ptr<TickMap> tick;
  loop::with_fast_law(controller, loop::BuiltInFastLaws{}, [&](auto entry, const auto& c) {
    using Law = typename decltype(entry)::template Law<double>;
    tick = std::make_unique<LinearTick<Law>>(structure, dt_s, plant, Law(c), fidelity);
  });
  if (!tick) {
    tick = std::make_unique<LinearTick<loop::ControllerLaw>>(structure, dt_s, plant, loop::ControllerLaw(controller),
                                                             fidelity);
  }
  return tick;
}

/// Holds a OneRunAtATime controller's run (a Python controller's thread state) while linearising.
class RunGuard {
 public:
  explicit RunGuard(const Controller& c) : one_(dynamic_cast<const OneRunAtATime*>(&c)) {
    if (one_) {
      lock_ = std::unique_lock<std::mutex>(one_->run_mutex());
      one_->begin_run();
    }
  }
  ~RunGuard() {
    if (one_) one_->end_run();
  }
  RunGuard(const RunGuard&) = delete;
  RunGuard& operator=(const RunGuard&) = delete;

 private:
  const OneRunAtATime* one_;
  std::unique_lock<std::mutex> lock_;
};

}  // namespace

LinearisedLoop linearise_loop(const StructureCase& structure, double dt_s, const PlantParameters& plant,
                              const Controller& controller, const LinearisationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("linearisation option " + why);
  if (!plant.IsValid(&why)) throw InputError(why);
  if (!(dt_s > 0.0 && std::isfinite(dt_s))) throw InputError(fmt::format("linearisation: loop step dt = {} s", dt_s));
  const auto* linearisable = dynamic_cast<const LinearisableController*>(&controller);
  if (linearisable && linearisable->period_ticks() != 1) {
    throw std::runtime_error(fmt::format("controller '{}' samples every {} ticks: the one-tick map of its loop is not "
                                         "time-invariant, and the analysis does not compose it over the period",
                                         controller.name(), linearisable->period_ticks()));
  }
  std::unique_ptr<Controller> ideal;
  if (linearisable) ideal = loop::call_controller(controller, [&] { return linearisable->idealised(); });
  const Controller& c = ideal ? *ideal : controller;
  const bool exact = options.method == LinearisationMethod::kSuperposition ||
                     (options.method == LinearisationMethod::kAuto && linearisable && linearisable->linear_law());

  RunGuard guard(controller);
  const auto tick = make_tick(structure, dt_s, plant, c, options.fidelity);
  LinearisedLoop out;
  out.dt_s = dt_s;
  out.exact = exact;
  out.frozen = linearisable && linearisable->frozen_adaptation();
  out.state_names = tick->state_names();
  out.rest_state = exact ? tick->initial_state() : rest_state(*tick, options, controller.name());
  fill_maps(*tick, out.rest_state, options, exact, out);
  // A held command: the four stage commands are one value that no stage's command changes.
  const double c_size = out.C.cwiseAbs().maxCoeff();
  bool held = out.D.cwiseAbs().maxCoeff() <= 1e-12 * std::max(c_size, 1e-300);
  for (int i = 1; i < kStages && held; ++i) held = (out.C.row(i) - out.C.row(0)).cwiseAbs().maxCoeff() <= 1e-12 * c_size;
  out.held_command = held;
  for (Eigen::Index j = 0; j < out.A.rows(); ++j) {
    if (is_constant_row(out.A, j) && out.B.row(j).cwiseAbs().maxCoeff() <= 1e-12) out.constant_states.push_back(static_cast<int>(j));
  }
  out.delay_ticks = plant.command_delay_ticks(dt_s);
  out.closed = closed_with_delay(out, out.delay_ticks);
  for (int i = 0; i < out.delay_ticks; ++i) {
    for (int s = 0; s < (held ? 1 : kStages); ++s) out.state_names.push_back(fmt::format("delay[{}].stage{}", i, s));
  }
  return out;
}

std::uint8_t margin_basis_of(const LinearisedLoop& loop) {
  std::uint8_t basis = loop.exact ? margin_basis::kExact : margin_basis::kLinearised;
  if (!loop.exact && !loop.non_smooth_states.empty()) basis |= margin_basis::kNonSmooth;
  if (loop.frozen) basis |= margin_basis::kFrozen;
  return basis;
}

Eigen::MatrixXd closed_with_delay(const LinearisedLoop& loop, int delay_ticks) {
  if (delay_ticks <= 0) {
    return loop.A + loop.B * (Eigen::Matrix4d::Identity() - loop.D).partialPivLu().solve(loop.C);
  }
  // A held command's line holds one value a tick (B·1, C's first row; D = 0), else four.
  const Eigen::MatrixXd b = loop.held_command ? Eigen::MatrixXd(loop.B * Eigen::Vector4d::Ones()) : loop.B;
  const Eigen::MatrixXd c = loop.held_command ? Eigen::MatrixXd(loop.C.row(0)) : loop.C;
  const Eigen::MatrixXd d = loop.held_command ? Eigen::MatrixXd::Zero(1, 1) : loop.D;
  const auto n = loop.A.rows(), p = b.cols();
  const Eigen::Index k = delay_ticks;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + p * k, n + p * k);
  const Eigen::Index last = n + p * (k - 1);  // o_{k−d}, what the plant sees
  m.topLeftCorner(n, n) = loop.A;
  m.block(0, last, n, p) = b;
  m.block(n, 0, p, n) = c;
  m.block(n, last, p, p) += d;
  for (Eigen::Index i = 1; i < k; ++i) m.block(n + p * i, n + p * (i - 1), p, p) = Eigen::MatrixXd::Identity(p, p);
  return m;
}

}  // namespace rths
