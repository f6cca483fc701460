// Controllers in the form the loop (loop.hpp) runs them, its "Law": any Controller through its
// virtual interface (one lane); the built-in PI-P, SMC, AMB, NSMC and ASMC for any lane type — the batched kernel
// runs them on Lanes<8>, simulate() on double without a virtual call per RK4 stage — each calling
// the controller's own lane-generic law, so that every form computes the same bits; and a
// plug-in's batched form. Defined outside the kernel's per-target code: their always-inlined
// functions become part of each target's code.
#pragma once

#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rths/control/amb_controller.hpp"
#include "rths/control/asmc_controller.hpp"
#include "rths/control/batched_controller.hpp"
#include "rths/control/nsmc_controller.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths::loop {

/// What a controller's own code raised inside the loop, with the controller named: the loop
/// reports it as the controller's, and anything else (out of memory, the loop's own errors) as
/// what it is.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Calls f() (a call into a controller's own code: a plug-in, a blocks diagram) and turns what it
/// throws into a ControllerError naming the controller.
template <class F>
decltype(auto) call_controller(const Controller& c, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::bad_alloc&) {
    throw ControllerError("controller '" + c.name() + "' ran out of memory");
  } catch (const std::exception& e) {
    throw ControllerError("controller '" + c.name() + "' threw: " + e.what());
  } catch (...) {
    throw ControllerError("controller '" + c.name() + "' threw something that is not a std::exception");
  }
}

/// What every law shares: sizes, the initial state, the logged signals of one run.
template <class L>
class LawBase {
 public:
  explicit LawBase(const Controller& c) : c_(c), info_(c.signal_info()), values_(info_.size(), 0.0) {}
  int num_continuous_states() const { return c_.num_continuous_states(); }
  int num_discrete_states() const { return c_.num_discrete_states(); }
  void initialize(std::span<double> xc, std::span<double> xd) const {
    call_controller(c_, [&] { c_.initialize(xc, xd); });
  }
  void initialize_scalar(std::span<double> xc, std::span<double> xd) const { initialize(xc, xd); }
  const std::vector<SignalInfo>& signal_info() const { return info_; }
  /// The logged signals of one run's tick (histories are kept only for single runs).
  const std::vector<double>& signals(const LaneInputs<double>& in, std::span<const double> xc,
                                     std::span<const double> xd) const {
    call_controller(c_, [&] { c_.signals(to_controller_inputs(in), xc, xd, values_); });
    return values_;
  }
  std::string name() const { return c_.name(); }

 protected:
  const Controller& c_;

 private:
  std::vector<SignalInfo> info_;
  mutable std::vector<double> values_;
};

/// Any Controller, one lane, through its virtual (scalar) interface.
class ControllerLaw : public LawBase<double> {
 public:
  /// Continuous states known only at run time.
  static constexpr std::size_t kFixedContinuousStates = std::dynamic_extent;
  explicit ControllerLaw(const Controller& c) : LawBase<double>(c), estimate_(c.tracking_estimate_signal()) {}
  void update_discrete(const LaneInputs<double>& in, std::span<const double> xc, std::span<double> xd) const {
    call_controller(c_, [&] { c_.update_discrete(to_controller_inputs(in), xc, xd); });
  }
  double evaluate(const LaneInputs<double>& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const {
    return call_controller(c_, [&] { return c_.evaluate(to_controller_inputs(in), xc, xd, dxc); });
  }
  double tracking_estimate(const LaneInputs<double>& in, std::span<const double> xc, std::span<const double> xd) const {
    return signals(in, xc, xd)[static_cast<std::size_t>(estimate_)];
  }

 private:
  int estimate_;
};

template <class L>
class PiPLaw : public LawBase<L> {
 public:
  static constexpr std::size_t kFixedContinuousStates = 0;
  explicit PiPLaw(const PiPController& c) : LawBase<L>(c), pip_(c) {}
  RTHS_INLINE void update_discrete(const LaneInputs<L>& in, std::span<const L>, std::span<L> xd) const {
    pip_.template update_discrete_lanes<L>(in, xd);
  }
  RTHS_INLINE L evaluate(const LaneInputs<L>&, std::span<const L>, std::span<const L> xd, std::span<L>) const {
    return pip_.template command_lanes<L>(xd);
  }
  /// PI-P has no tracking estimate (the study reader and simulate() refuse to ask for one).
  RTHS_INLINE L tracking_estimate(const LaneInputs<L>& in, std::span<const L>, std::span<const L>) const {
    return in.x_m_m;
  }

 private:
  const PiPController& pip_;
};

template <class L>
class SmcLaw : public LawBase<L> {
 public:
  /// Sized at run time on purpose: with its 7 states in fixed arrays (18 states in all), RK4's
  /// stages no longer fit the registers and the batch ran 10 % slower (measured).
  static constexpr std::size_t kFixedContinuousStates = std::dynamic_extent;
  explicit SmcLaw(const SmcController& c) : LawBase<L>(c), smc_(c) {}
  RTHS_INLINE void update_discrete(const LaneInputs<L>&, std::span<const L>, std::span<L>) const {}
  RTHS_INLINE L evaluate(const LaneInputs<L>& in, std::span<const L> xc, std::span<const L>, std::span<L> dxc) const {
    return smc_.template evaluate_lanes<L>(in, xc, dxc);
  }
  RTHS_INLINE L tracking_estimate(const LaneInputs<L>&, std::span<const L> xc, std::span<const L>) const {
    return smc_.template tracking_estimate_lanes<L>(xc);
  }

 private:
  const SmcController& smc_;
};

template <class L>
class AmbLaw : public LawBase<L> {
 public:
  static constexpr std::size_t kFixedContinuousStates = std::dynamic_extent;
  explicit AmbLaw(const AmbController& c) : LawBase<L>(c), amb_(c) {}
  RTHS_INLINE void update_discrete(const LaneInputs<L>& in, std::span<const L> xc, std::span<L> xd) const {
    amb_.template update_discrete_lanes<L>(in, xc, xd);
  }
  RTHS_INLINE L evaluate(const LaneInputs<L>&, std::span<const L> xc, std::span<const L> xd, std::span<L> dxc) const {
    return amb_.template evaluate_lanes<L>(xc, xd, dxc);
  }
  /// AMB has no tracking estimate.
  RTHS_INLINE L tracking_estimate(const LaneInputs<L>& in, std::span<const L>, std::span<const L>) const {
    return in.x_m_m;
  }

 private:
  const AmbController& amb_;
};

/// NSMC and ASMC: continuous laws with a tracking estimate, like SMC.
template <class C, class L>
class ContinuousLaw : public LawBase<L> {
 public:
  static constexpr std::size_t kFixedContinuousStates = std::dynamic_extent;
  explicit ContinuousLaw(const C& c) : LawBase<L>(c), c_(c) {}
  RTHS_INLINE void update_discrete(const LaneInputs<L>&, std::span<const L>, std::span<L>) const {}
  RTHS_INLINE L evaluate(const LaneInputs<L>& in, std::span<const L> xc, std::span<const L>, std::span<L> dxc) const {
    return c_.template evaluate_lanes<L>(in, xc, dxc);
  }
  RTHS_INLINE L tracking_estimate(const LaneInputs<L>&, std::span<const L> xc, std::span<const L>) const {
    return c_.template tracking_estimate_lanes<L>(xc);
  }

 private:
  const C& c_;
};
template <class L>
using NsmcLaw = ContinuousLaw<NsmcController, L>;
template <class L>
using AsmcLaw = ContinuousLaw<AsmcController, L>;

/// A plug-in's batched form (batched_controller.hpp), for the batched kernel: virtual calls into
/// the plug-in's own code.
class PluginBatchLaw : public LawBase<BatchLanes> {
 public:
  static constexpr std::size_t kFixedContinuousStates = std::dynamic_extent;
  PluginBatchLaw(const Controller& c, const BatchedController& b) : LawBase<BatchLanes>(c), b_(b) {}
  void update_discrete(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                       std::span<BatchLanes> xd) const {
    call_controller(c_, [&] { b_.update_discrete(in, xc, xd); });
  }
  BatchLanes evaluate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                      std::span<const BatchLanes> xd, std::span<BatchLanes> dxc) const {
    BatchLanes y_gc(0.0);
    call_controller(c_, [&] { b_.evaluate(in, xc, xd, dxc, y_gc); });
    return y_gc;
  }
  BatchLanes tracking_estimate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                               std::span<const BatchLanes> xd) const {
    BatchLanes estimate(0.0);
    call_controller(c_, [&] { b_.tracking_estimate(in, xc, xd, estimate); });
    return estimate;
  }

 private:
  const BatchedController& b_;
};

/// The built-in controller types whose law the loop runs without a virtual call, for one run
/// (single_run.cpp) and for a batch (batch_kernel.cpp): each entry pairs the controller class
/// with its law template, compiled into every instruction set the kernel dispatches to. A new
/// built-in type's fast path is its law above plus one entry here; a type without an entry runs
/// through its virtual interface (and batches only through a BatchedController form).
template <class C, template <class> class LawOf>
struct FastLaw {
  using Controller = C;
  template <class L>
  using Law = LawOf<L>;
};
template <class... Entries>
struct FastLaws {};
using BuiltInFastLaws = FastLaws<FastLaw<PiPController, PiPLaw>, FastLaw<SmcController, SmcLaw>,
                                 FastLaw<AmbController, AmbLaw>, FastLaw<NsmcController, NsmcLaw>,
                                 FastLaw<AsmcController, AsmcLaw>>;

/// Calls run(entry, controller-as-its-class) for the first entry of `laws` whose class
/// `controller` is, and returns true; false when none is.
template <class Run, class... Entries>
bool with_fast_law(const Controller& controller, FastLaws<Entries...>, Run&& run) {
  const auto try_entry = [&](auto entry) {
    using Entry = decltype(entry);
    const auto* c = dynamic_cast<const typename Entry::Controller*>(&controller);
    if (c) run(entry, *c);
    return c != nullptr;
  };
  return (try_entry(Entries{}) || ...);
}

/// True when the loop has a fast law for `controller` (BuiltInFastLaws).
inline bool has_fast_law(const Controller& controller) {
  return with_fast_law(controller, BuiltInFastLaws{}, [](auto, const auto&) {});
}

}  // namespace rths::loop
