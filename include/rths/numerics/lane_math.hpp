// The transcendental functions of a tick (the sensor noise's Box–Muller transform), written once
// for every lane type with + − × ÷ and √ only (lanes.hpp), so that a run computes the same bits
// alone, in any lane of a batch, and whichever instruction set the kernel dispatched — and on any
// machine, which the C library's log and sincos do not promise (glibc picks FMA or non-FMA code
// at run time). Accurate to a few units in the last place over the ranges below (tested against
// std::log and std::sin/std::cos).
//
// log_of: natural log of a positive normal x, as log(m · 2^e) = e·ln 2 + log(m), m in [√½, √2),
// log(m) = log(1 + f) = 2·atanh(s) with s = f/(2 + f), summed as
//   f − (f²/2 − s·(f²/2 + R)),  R = Σ_{k=1..10} 2·s^{2k}/(2k + 1)
// (the atanh series; the large term f = m − 1 is exact), and ln 2 split in two so that e·ln2_hi is
// exact.
//
// sincospi_of: sin(πv) and cos(πv) for v in [−1, 1]: v = q/2 + r with q = round(2v) and
// |r| ≤ 1/4 (both exact), Taylor series of sin(πr) (to r^17) and cos(πr) (to r^16), then the
// quadrant q.
#pragma once

#include "rths/numerics/lanes.hpp"

namespace rths {

template <class L>
RTHS_INLINE L log_of(const L& x) {
  constexpr double kSqrt2 = 1.4142135623730951;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 rounded to 32 significant bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 − kLn2Hi
  L e;
  L m = split_exponent(x, e);
  const auto big = m > kSqrt2;
  m = select(big, m * 0.5, m);
  e = select(big, e + 1.0, e);
  const L f = m - 1.0;
  const L s = f / (2.0 + f);
  const L z = s * s;
  // 2/(2k + 1) for k = 1 .. 10, Horner in z.
  L r = 2.0 / 21.0;
  r = r * z + 2.0 / 19.0;
  r = r * z + 2.0 / 17.0;
  r = r * z + 2.0 / 15.0;
  r = r * z + 2.0 / 13.0;
  r = r * z + 2.0 / 11.0;
  r = r * z + 2.0 / 9.0;
  r = r * z + 2.0 / 7.0;
  r = r * z + 2.0 / 5.0;
  r = r * z + 2.0 / 3.0;
  r = r * z;
  const L hfsq = 0.5 * f * f;
  return e * kLn2Hi + ((f - (hfsq - s * (hfsq + r))) + e * kLn2Lo);
}

template <class L>
RTHS_INLINE void sincospi_of(const L& v, L& sin_out, L& cos_out) {
  const L q = round_half_away(2.0 * v);
  const L r = v - 0.5 * q;
  const L z = r * r;
  // (−1)^k π^(2k+1)/(2k+1)!, k = 0 .. 8.
  L s = 7.952054001475513e-07;
  s = s * z + -2.1915353447830217e-05;
  s = s * z + 0.00046630280576761255;
  s = s * z + -0.0073704309457143504;
  s = s * z + 0.08214588661112823;
  s = s * z + -0.5992645293207921;
  s = s * z + 2.5501640398773455;
  s = s * z + -5.16771278004997;
  s = s * z + 3.141592653589793;
  s = s * r;
  // (−1)^k π^(2k)/(2k)!, k = 0 .. 8.
  L c = 4.303069587032947e-06;
  c = c * z + -0.0001046381049248457;
  c = c * z + 0.0019295743094039231;
  c = c * z + -0.02580689139001406;
  c = c * z + 0.2353306303588932;
  c = c * z + -1.3352627688545895;
  c = c * z + 4.0587121264167685;
  c = c * z + -4.934802200544679;
  c = c * z + 1.0;
  // sin(π(r + q/2)), cos(π(r + q/2)) for q = −2 .. 2.
  const L minus_s = -s, minus_c = -c;
  sin_out = select(q == 0.0, s, select(q == 1.0, c, select(q == -1.0, minus_c, minus_s)));
  cos_out = select(q == 0.0, c, select(q == 1.0, minus_s, select(q == -1.0, s, minus_c)));
}

/// Box–Muller as Random123's r123::boxmuller(u0, u1) (same uniforms, same formula), with the
/// functions above: x = sin(π·v)·ρ, y = cos(π·v)·ρ, ρ = √(−2 log u), v in [−1, 1], u in (0, 1].
template <class L>
RTHS_INLINE void box_muller(const L& v, const L& u, L& x, L& y) {
  L s, c;
  sincospi_of(v, s, c);
  const L rho = sqrt_of(-2.0 * log_of(u));
  x = s * rho;
  y = c * rho;
}

}  // namespace rths
