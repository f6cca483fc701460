// A controller built from linear blocks (block_diagram.hpp): `type = "blocks"` in a study, a
// registry entry like the others whose parameters are the command signal (`output`) and the
// diagram (`block`, the entry's [[controllers.LABEL.block]] tables).
//
// Control law: the diagram's `output` signal is the command y_gc (m). States: the continuous
// blocks' states are the controller's continuous states (integrated by the loop's RK4, the
// diagram evaluated at every stage); the discrete blocks' states and held outputs are its
// discrete states (updated at t_k, controller.hpp's timing contract). No logged signals beyond
// the loop's own. The 1-lane and batched forms run the same template
// (BlockDiagram::evaluate), so a run gives the same bits alone or in a batch.
#pragma once

#include <memory>
#include <string>

#include "rths/control/batched_controller.hpp"
#include "rths/control/block_diagram.hpp"
#include "rths/control/controller.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/control/parameter_schema.hpp"

namespace rths {

class BlocksController final : public Controller, public BatchedController, public BuiltForLoopStep,
                               public LinearisableController {
 public:
  struct Options {
    /// The signal that is the command y_gc (m): a block's name.
    std::string output;
    /// The diagram's blocks (block_diagram.hpp); required.
    std::shared_ptr<const BlockDiagramSpec> block;
  };
  static const OptionsSchema<Options>& schema();
  /// The registry entry "blocks"; its design_warnings lists unstable poles.
  static ControllerType type();

  /// Compiles the diagram at the context's loop step; InputError as BlockDiagram, and
  /// std::invalid_argument without a diagram.
  BlocksController(const ControllerContext& context, const Options& options);

  std::string name() const override { return "blocks"; }
  int num_continuous_states() const override { return diagram_.num_continuous_states(); }
  int num_discrete_states() const override { return diagram_.num_discrete_states(); }
  void update_discrete(const ControllerInputs& in, std::span<const double> xc, std::span<double> xd) const override;
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override;

  void update_discrete(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                       std::span<BatchLanes> xd) const override;
  void evaluate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc, std::span<const BatchLanes> xd,
                std::span<BatchLanes> dxc, BatchLanes& y_gc_m) const override;

  const BlockDiagram& diagram() const { return diagram_; }

  double built_for_dt_s() const override { return dt_s_; }
  /// Every block is linear once idealised (saturation blocks lose their limits).
  bool linear_law() const override { return true; }
  /// The diagram with ideal converters (ad, da) and unbounded saturation blocks.
  std::unique_ptr<Controller> idealised() const override;
  long long period_ticks() const override { return diagram_.sample_period_ticks(); }

 private:
  /// The command after one evaluation of the diagram (kUpdate: step 1 at t_k; else a stage).
  template <bool kUpdate, class L>
  L run(const LaneInputs<L>& in, const L* xc, std::conditional_t<kUpdate, L*, const L*> xd, L* dxc) const;

  Options options_;
  BlockDiagram diagram_;
  double dt_s_;
};

}  // namespace rths
