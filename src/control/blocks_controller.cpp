#include "rths/control/blocks_controller.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace rths {

namespace {

/// The diagram to compile: the given blocks with the command signal `output`.
BlockDiagramSpec spec_of(const BlocksController::Options& options) {
  if (!options.block) {
    throw std::invalid_argument("a blocks controller needs its diagram: [[controllers.LABEL.block]] tables (name, "
                                "type, input, ...)");
  }
  BlockDiagramSpec spec = *options.block;
  spec.output = options.output;
  return spec;
}

}  // namespace

const OptionsSchema<BlocksController::Options>& BlocksController::schema() {
  static const auto s =
      OptionsSchema<Options>("blocks")
          .text("output", &Options::output, {}, "required: the signal that is the command y_gc (m), a block's name")
          .diagram("block", &Options::block,
                   "the blocks: [[controllers.LABEL.block]] tables (name, type, input or inputs, and the type's "
                   "keys); see \"Blocks controllers\" in docs/study-format.md");
  return s;
}

ControllerType BlocksController::type() {
  ControllerType t = controller_type<BlocksController>(
      "blocks",
      "Linear blocks wired by named signals (gain, sum, saturation, ad, da, transfer-function, state-space), from "
      "the study file or a MATLAB .mat file");
  t.design_warnings = [](const Controller& c) {
    std::vector<std::string> out;
    const auto poles = static_cast<const BlocksController&>(c).diagram().unstable_poles();
    if (poles.empty()) return out;
    std::string list;
    for (const auto& p : poles) list += (list.empty() ? "" : "; ") + p;
    out.push_back("has unstable poles (" + list + "); it runs, but check the design");
    return out;
  };
  return t;
}

BlocksController::BlocksController(const ControllerContext& context, const Options& options)
    : options_(options), diagram_(spec_of(options), context.dt_s), dt_s_(context.dt_s) {}

std::unique_ptr<Controller> BlocksController::idealised() const {
  auto spec = std::make_shared<BlockDiagramSpec>(*options_.block);
  for (auto& b : spec->blocks) {
    b.converters = ideal_converters();
    if (b.type == "saturation") {
      b.lower = -1e300;  // the diagram wants finite limits
      b.upper = 1e300;
    }
  }
  Options ideal = options_;
  ideal.block = spec;
  return std::make_unique<BlocksController>(ControllerContext{.dt_s = dt_s_}, ideal);
}

template <bool kUpdate, class L>
L BlocksController::run(const LaneInputs<L>& in, const L* xc, std::conditional_t<kUpdate, L*, const L*> xd,
                        L* dxc) const {
  const L inputs[BlockDiagram::kNumInputSignals] = {in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
  std::array<L, BlockDiagram::kNumInputSignals + BlockDiagram::kMaxBlocks> sig;
  const auto tick = static_cast<long long>(std::llround(in.t_s / dt_s_));
  diagram_.evaluate<kUpdate, L>(inputs, xc, xd, dxc, tick, sig.data());
  return sig[static_cast<std::size_t>(diagram_.output_signal())];
}

void BlocksController::update_discrete(const ControllerInputs& in, std::span<const double> xc,
                                       std::span<double> xd) const {
  const LaneInputs<double> lanes{in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
  run<true, double>(lanes, xc.data(), xd.data(), nullptr);
}

double BlocksController::evaluate(const ControllerInputs& in, std::span<const double> xc,
                                  std::span<const double> xd, std::span<double> dxc) const {
  const LaneInputs<double> lanes{in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N};
  return run<false, double>(lanes, xc.data(), xd.data(), dxc.data());
}

void BlocksController::update_discrete(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                                       std::span<BatchLanes> xd) const {
  run<true, BatchLanes>(in, xc.data(), xd.data(), nullptr);
}

void BlocksController::evaluate(const LaneInputs<BatchLanes>& in, std::span<const BatchLanes> xc,
                                std::span<const BatchLanes> xd, std::span<BatchLanes> dxc, BatchLanes& y_gc_m) const {
  y_gc_m = run<false, BatchLanes>(in, xc.data(), xd.data(), dxc.data());
}

}  // namespace rths
