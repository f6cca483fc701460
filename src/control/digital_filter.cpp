#include "rths/control/digital_filter.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rths {

// The steps of the design, in the order (and so with the roundings) of GNU Octave's signal
// package: a 4th-order low-pass's coefficients are ill-conditioned (a(1) ≈ 8.5e-7 at 20 Hz and
// 4096 Hz, so a last-bit change in a moves the DC gain by 1e-9), and with the same steps the
// filter's output follows the reference's to rounding instead of to 1e-9.
DigitalFilter<4> butterworth_lowpass4(double cutoff_Hz, double dt_s) {
  using Complex = std::complex<double>;
  const double fs = 1.0 / dt_s;
  if (!(cutoff_Hz > 0.0 && cutoff_Hz < fs / 2.0) || !std::isfinite(cutoff_Hz)) {
    throw std::invalid_argument("Butterworth cut-off " + std::to_string(cutoff_Hz) + " Hz: expected between 0 and " +
                                std::to_string(fs / 2.0) + " Hz (half the loop rate)");
  }
  constexpr int kOrder = 4;
  constexpr double kT = 2.0;  // the design's sampling period: frequencies normalised to Nyquist = 1
  const double wn = cutoff_Hz / (fs / 2.0);
  const double warped = 2.0 / kT * std::tan(std::numbers::pi * wn / kT);  // prewarped cut-off
  // The analog prototype's poles exp(iπ(2k + n − 1)/(2n)), scaled to the cut-off, with gain 1/(1/wc)^(−n).
  std::array<Complex, kOrder> poles;
  for (int k = 1; k <= kOrder; ++k) {
    const Complex i_pi(0.0, std::numbers::pi);
    poles[k - 1] = warped * std::exp(i_pi * static_cast<double>(2 * k + kOrder - 1) / static_cast<double>(2 * kOrder));
  }
  const double analog_gain = std::pow(1.0 / warped, -kOrder);
  // Bilinear rule: z = (2 + sT)/(2 − sT); gain over Π (2 − pT)/T; four zeros at z = −1.
  Complex denominator(1.0, 0.0);
  for (const Complex& p : poles) denominator *= (2.0 - p * kT) / kT;
  const double gain = (Complex(analog_gain, 0.0) / denominator).real();
  std::array<Complex, kOrder> z_poles;
  for (int k = 0; k < kOrder; ++k) z_poles[k] = (2.0 + poles[k] * kT) / (2.0 - poles[k] * kT);
  // a(z) = Π (1 − p z⁻¹): coefficients by one root at a time.
  std::array<Complex, kOrder + 1> a{Complex(1.0, 0.0)};
  for (int j = 0; j < kOrder; ++j) {
    const std::array<Complex, kOrder + 1> previous = a;
    for (int i = 1; i <= j + 1; ++i) a[i] = previous[i] - z_poles[j] * previous[i - 1];
  }
  const std::array<double, kOrder + 1> b{gain, 4.0 * gain, 6.0 * gain, 4.0 * gain, gain};
  return DigitalFilter<4>(b, {a[0].real(), a[1].real(), a[2].real(), a[3].real(), a[4].real()});
}

}  // namespace rths
