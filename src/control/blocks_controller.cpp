#include "rths/control/blocks_controller.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace rths {

BlocksController::BlocksController(const ControllerContext& context, const BlockDiagramSpec& spec)
    : diagram_(spec, context.dt_s), dt_s_(context.dt_s) {}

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
