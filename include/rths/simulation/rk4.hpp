// Classical fixed-step fourth-order Runge–Kutta: the one integrator of the virtual RTHS loop
// (BENCHMARK.md §4), over all continuous states at once.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "rths/simulation/lanes.hpp"

namespace rths {

/// Stage index and time offset within the step [t_k, t_k + h]: stage 0 at 0, stages 1 and 2
/// at h/2, stage 3 at h. Blocks that differ by stage (Simulink's Derivative block, the stage's
/// a_g sample) read these.
struct Rk4Stage {
  int index;        ///< 0..3
  double offset_s;  ///< time since t_k, s
};

/// Scratch space for rk4_step, sized once per run so that the loop never allocates. L is the
/// lane type (rths/simulation/lanes.hpp): double for one run.
template <class L>
class BasicRk4Workspace {
 public:
  explicit BasicRk4Workspace(std::size_t n) : k1(n), k2(n), k3(n), k4(n), y_stage(n) {}
  std::size_t size() const { return k1.size(); }
  std::vector<L> k1, k2, k3, k4, y_stage;
};
using Rk4Workspace = BasicRk4Workspace<double>;

/// Advances y from t to t + h. `f(stage, y_stage, dy)` writes dy/dt at stage time
/// t + stage.offset_s. y_{k+1} = y_k + h/6 (k1 + 2 k2 + 2 k3 + k4).
template <class L, class Derivative>
RTHS_INLINE void rk4_step(Derivative&& f, double h, std::span<L> y, BasicRk4Workspace<L>& w) {
  const std::size_t n = y.size();
  L* ys = w.y_stage.data();
  f(Rk4Stage{0, 0.0}, std::span<const L>(y.data(), n), std::span<L>(w.k1.data(), n));
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * w.k1[i];
  f(Rk4Stage{1, 0.5 * h}, std::span<const L>(ys, n), std::span<L>(w.k2.data(), n));
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * w.k2[i];
  f(Rk4Stage{2, 0.5 * h}, std::span<const L>(ys, n), std::span<L>(w.k3.data(), n));
  for (std::size_t i = 0; i < n; ++i) ys[i] = y[i] + h * w.k3[i];
  f(Rk4Stage{3, h}, std::span<const L>(ys, n), std::span<L>(w.k4.data(), n));
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) {
    y[i] += h6 * (w.k1[i] + 2.0 * w.k2[i] + 2.0 * w.k3[i] + w.k4[i]);
  }
}

/// The same for a state vector of a size N known at compile time: the stages' values are local
/// arrays, which the compiler keeps in registers (the batched kernel's built-in controllers).
/// The same operations in the same order as above: the same bits.
template <class L, std::size_t N, class Derivative>
  requires(N != std::dynamic_extent)
RTHS_INLINE void rk4_step(Derivative&& f, double h, std::span<L, N> y) {
  std::array<L, N> y0, k, ys, sum;
  for (std::size_t i = 0; i < N; ++i) y0[i] = y[i];
  f(Rk4Stage{0, 0.0}, std::span<const L, N>(y0), std::span<L, N>(k));
  for (std::size_t i = 0; i < N; ++i) {
    sum[i] = k[i];
    ys[i] = y0[i] + 0.5 * h * k[i];
  }
  f(Rk4Stage{1, 0.5 * h}, std::span<const L, N>(ys), std::span<L, N>(k));
  for (std::size_t i = 0; i < N; ++i) {
    sum[i] = sum[i] + 2.0 * k[i];
    ys[i] = y0[i] + 0.5 * h * k[i];
  }
  f(Rk4Stage{2, 0.5 * h}, std::span<const L, N>(ys), std::span<L, N>(k));
  for (std::size_t i = 0; i < N; ++i) {
    sum[i] = sum[i] + 2.0 * k[i];
    ys[i] = y0[i] + h * k[i];
  }
  f(Rk4Stage{3, h}, std::span<const L, N>(ys), std::span<L, N>(k));
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < N; ++i) y[i] = y0[i] + h6 * (sum[i] + k[i]);
}

template <class Derivative>
void rk4_step(Derivative&& f, double h, std::span<double> y, Rk4Workspace& w) {
  rk4_step<double>(std::forward<Derivative>(f), h, y, w);
}

}  // namespace rths
