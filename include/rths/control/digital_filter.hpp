// A digital transfer function b(z)/a(z) of fixed order run in transposed direct form II (the form
// of MATLAB's and Octave's filter()), and the Butterworth low-pass design of MATLAB's butter():
// the AMB compensator's noise filters (docs/model.md §14).
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "rths/numerics/lanes.hpp"

namespace rths {

/// y_k = (b0 + b1 z⁻¹ + … + bN z⁻ᴺ)/(1 + a1 z⁻¹ + … + aN z⁻ᴺ) u_k with N states s:
///   y = s0 + b0 u,  s_i = (s_{i+1} − a_{i+1} y) + b_{i+1} u,  s_{N−1} = b_N u − a_N y,
/// summed in that order, as Octave's filter() sums (the AMB's third differences of B's output
/// amplify a last-bit difference to 1e-9 within a second of noise).
template <std::size_t N>
class DigitalFilter {
 public:
  DigitalFilter() = default;
  /// b and a of length N + 1, a[0] = 1.
  DigitalFilter(const std::array<double, N + 1>& b, const std::array<double, N + 1>& a) : b_(b), a_(a) {}

  /// One step: input u_k, states s (N values, updated); returns y_k. Generic over the lane type.
  template <class L>
  RTHS_INLINE L step(const L& u, std::span<L> s) const {
    const L y = s[0] + b_[0] * u;
    for (std::size_t i = 0; i + 1 < N; ++i) s[i] = s[i + 1] - a_[i + 1] * y + b_[i + 1] * u;
    s[N - 1] = b_[N] * u - a_[N] * y;
    return y;
  }

  const std::array<double, N + 1>& b() const { return b_; }
  const std::array<double, N + 1>& a() const { return a_; }

 private:
  std::array<double, N + 1> b_{};
  std::array<double, N + 1> a_{};
};

/// The fourth-order digital Butterworth low-pass with cut-off `cutoff_Hz` at the sample step
/// `dt_s`, as MATLAB's butter(4, cutoff/(fs/2)): the analog prototype's poles scaled to the
/// prewarped cut-off 2 fs tan(π cutoff/fs), mapped by the bilinear rule, four zeros at z = −1,
/// unit gain at DC. Throws std::invalid_argument unless 0 < cutoff < fs/2.
DigitalFilter<4> butterworth_lowpass4(double cutoff_Hz, double dt_s);

}  // namespace rths
