// The optional batched form of a controller: the same law on kBatchLanes runs at once (one
// per lane, rths/numerics/lanes.hpp), so that campaigns run it in the batched kernel. A
// plug-in opts in by deriving its controller from BatchedController as well as Controller
// (RTHS_CONTROLLER_PLUGIN finds it); without it, the plug-in's runs go one at a time.
//
// Contract: each lane must compute exactly what the scalar methods compute for that run — write
// the law once as a template over the lane type and call it from both (see
// examples/feedforward-plugin/) — and build with -ffp-contract=off (rths::rths adds it), so that
// a run's results do not depend on whether it ran in a batch. The states are those of the scalar
// form, one lane per run; the time t_s is common to the lanes.
#pragma once

#include <span>

#include "rths/control/controller.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

class BatchedController {
 public:
  virtual ~BatchedController() = default;

  /// Step 1 of the timing contract (controller.hpp), on every lane. Default: no discrete part.
  virtual void update_discrete(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                               std::span<BatchLanes> xd) const {
    (void)in;
    (void)xc;
    (void)xd;
  }
  /// Step 3, on every lane: writes y_gc (m) and the derivatives of xc. (Lanes are passed by
  /// reference, never by value: the plug-in and the kernel may be compiled for different
  /// instruction sets, whose ways of passing vectors differ.)
  virtual void evaluate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                        std::span<const BatchLanes> xd, std::span<BatchLanes> dxc, BatchLanes& y_gc_m) const = 0;
  /// Writes the tracking estimate (signals()[tracking_estimate_signal()]) of every lane, m; only
  /// asked for when the controller reports one.
  virtual void tracking_estimate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                                 std::span<const BatchLanes> xd, BatchLanes& estimate_m) const {
    (void)xc;
    (void)xd;
    estimate_m = in.x_m_m;
  }
};

}  // namespace rths
