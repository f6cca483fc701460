// Classical fixed-step fourth-order Runge–Kutta: the one integrator of the virtual RTHS loop
// (docs/model.md §4), over all continuous states at once.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "rths/numerics/lane_array.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths {

/// Stage index and time offset within the step [t_k, t_k + h]: stage 0 at 0, stages 1 and 2
/// at h/2, stage 3 at h. Blocks that differ by stage (Simulink's Derivative block, the stage's
/// a_g sample) read these.
struct Rk4Stage {
  int index;        ///< 0..3
  double offset_s;  ///< time since t_k, s
};

/// The stages of one step, on scratch k1..k4 and ys of y's size: y_{k+1} = y_k + h/6 (k1 +
/// 2 k2 + 2 k3 + k4). The one body of both rk4_step forms below.
template <class L, std::size_t N, class Derivative>
RTHS_INLINE void rk4_stages(Derivative& f, double h, std::span<L, N> y, std::span<L, N> k1, std::span<L, N> k2,
                            std::span<L, N> k3, std::span<L, N> k4, std::span<L, N> ys) {
  const std::size_t n = y.size();
  f(Rk4Stage{0, 0.0}, std::span<const L, N>(y), k1);
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * k1[i];
  f(Rk4Stage{1, 0.5 * h}, std::span<const L, N>(ys), k2);
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * k2[i];
  f(Rk4Stage{2, 0.5 * h}, std::span<const L, N>(ys), k3);
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + h * k3[i];
  f(Rk4Stage{3, h}, std::span<const L, N>(ys), k4);
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) y[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/// Scratch space for rk4_step, sized once per run so that the loop never allocates. L is the
/// lane type (rths/numerics/lanes.hpp): double for one run.
template <class L>
class BasicRk4Workspace {
 public:
  explicit BasicRk4Workspace(std::size_t n) : k1(n), k2(n), k3(n), k4(n), ys(n) {}
  std::size_t size() const { return k1.size(); }
  LaneArray<L> k1, k2, k3, k4, ys;
};
using Rk4Workspace = BasicRk4Workspace<double>;

/// Advances y from t to t + h. `f(stage, y_stage, dy)` writes dy/dt at stage time
/// t + stage.offset_s.
template <class L, class Derivative>
RTHS_INLINE void rk4_step(Derivative&& f, double h, std::span<L> y, BasicRk4Workspace<L>& w) {
  const std::size_t n = y.size();
  rk4_stages<L, std::dynamic_extent>(f, h, y, std::span<L>(w.k1.data(), n), std::span<L>(w.k2.data(), n),
                                     std::span<L>(w.k3.data(), n), std::span<L>(w.k4.data(), n),
                                     std::span<L>(w.ys.data(), n));
}

/// The same for a state vector of a size N known at compile time: the scratch is local arrays,
/// which the compiler keeps in registers (the batched kernel's PI-P).
template <class L, std::size_t N, class Derivative>
  requires(N != std::dynamic_extent)
RTHS_INLINE void rk4_step(Derivative&& f, double h, std::span<L, N> y) {
  std::array<L, N> k1, k2, k3, k4, ys;
  rk4_stages<L, N>(f, h, y, std::span<L, N>(k1), std::span<L, N>(k2), std::span<L, N>(k3), std::span<L, N>(k4),
                   std::span<L, N>(ys));
}

template <class Derivative>
void rk4_step(Derivative&& f, double h, std::span<double> y, Rk4Workspace& w) {
  rk4_step<double>(std::forward<Derivative>(f), h, y, w);
}

}  // namespace rths
