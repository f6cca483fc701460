// J1–J9 (BENCHMARK.md §7) for any lane type (rths/simulation/lanes.hpp): criteria.cpp computes
// one run's with L = double, the batched kernel all lanes of a batch at once with Lanes<W>. Each
// lane performs exactly the operations of the scalar code, in the same order (four accumulators
// for the dot products, sums left to right), so a lane's J equal the run's alone.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "rths/simulation/criteria.hpp"
#include "rths/simulation/lanes.hpp"

namespace rths::criteria {

/// Throws std::invalid_argument when a run has too few ticks for J1's lag search.
inline void require_enough_samples(std::size_t n) {
  if (n < static_cast<std::size_t>(kMaxCorrelationLag) + 2) {
    throw std::invalid_argument("criteria: J1: " + std::to_string(n) + " samples are too few for lags up to " +
                                std::to_string(kMaxCorrelationLag));
  }
}

template <class L>
RTHS_INLINE L mean(const L* v, std::size_t n) {
  L s(0.0);
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return s / static_cast<double>(n);
}

/// Lag ℓ in 0..max_lag maximising the Pearson correlation of tracking[ℓ..] with target[..N−ℓ],
/// per lane (as a double), for signals already centred on their whole-run means (the
/// correlation is invariant to the shift; it limits cancellation). The window sums of lag ℓ
/// differ from the whole-run sums by at most max_lag terms, so only the cross term costs O(N) per
/// lag, and nothing allocates. The sizes are checked by the caller.
template <class L>
RTHS_INLINE L best_centred_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag) {
  L sx_all(0.0), sxx_all(0.0), sy_all(0.0), syy_all(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    sx_all += x[i];
    sxx_all += x[i] * x[i];
    sy_all += y[i];
    syy_all += y[i] * y[i];
  }
  // The cross terms Σ x[ℓ+i]·y[i] of every lag, each with four accumulators (term i into
  // accumulator i mod 4 over the first ⌊m/4⌋·4 terms, the tail into the first; summed
  // (a0 + a1) + (a2 + a3)), which keeps the sums pipelined without -ffast-math. They are computed
  // in blocks of i so that the signals stay in cache; every accumulator still adds its terms in
  // increasing i.
  constexpr std::size_t kMaxLags = 64;
  constexpr std::size_t kBlock = 256;
  const std::size_t lags = static_cast<std::size_t>(max_lag) + 1;
  if (lags > kMaxLags) throw std::invalid_argument("criteria: J1: at most 63 lags");
  L acc[kMaxLags][4];
  for (std::size_t l = 0; l < lags; ++l) {
    for (auto& a : acc[l]) a = L(0.0);
  }
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    for (std::size_t l = 0; l < lags; ++l) {
      const std::size_t m = n - l, body = m / 4 * 4;
      const std::size_t end = b0 + kBlock < m ? b0 + kBlock : m;
      const L* xl = x + l;
      std::size_t i = b0;
      for (; i + 4 <= end && i + 4 <= body; i += 4) {
        acc[l][0] += xl[i] * y[i];
        acc[l][1] += xl[i + 1] * y[i + 1];
        acc[l][2] += xl[i + 2] * y[i + 2];
        acc[l][3] += xl[i + 3] * y[i + 3];
      }
      for (; i < end; ++i) acc[l][i < body ? i % 4 : 0] += xl[i] * y[i];
    }
  }
  L best(0.0);
  L best_r(-std::numeric_limits<double>::infinity());
  for (int lag = 0; lag <= max_lag; ++lag) {
    const std::size_t l = static_cast<std::size_t>(lag);
    const std::size_t m = n - l;  // x[l..n), y[0..m)
    L sx = sx_all, sxx = sxx_all, sy = sy_all, syy = syy_all;
    for (std::size_t i = 0; i < l; ++i) {  // x[0..l) and y[m..n) fall out of the window
      const L dx = x[i];
      const L dy = y[m + i];
      sx -= dx;
      sxx -= dx * dx;
      sy -= dy;
      syy -= dy * dy;
    }
    const L sxy = (acc[l][0] + acc[l][1]) + (acc[l][2] + acc[l][3]);
    const double dm = static_cast<double>(m);
    const L cov = sxy - sx * sy / dm;
    const L var = (sxx - sx * sx / dm) * (syy - sy * sy / dm);
    const L r = select(var > 0.0, cov / sqrt_of(var), L(0.0));
    const auto better = r > best_r;
    best_r = select(better, r, best_r);
    best = select(better, L(static_cast<double>(lag)), best);
  }
  return best;
}

/// Subtracts each signal's whole-run mean in place, then best_centred_correlation_lag.
template <class L>
RTHS_INLINE L best_correlation_lag_in_place(L* y, L* x, std::size_t n, int max_lag) {
  const L mx = mean(x, n);
  const L my = mean(y, n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = x[i] - mx;
    y[i] = y[i] - my;
  }
  return best_centred_correlation_lag(y, x, n, max_lag);
}

/// The same on copies of the signals.
template <class L>
L best_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag) {
  std::vector<L> yc(y, y + n), xc(x, x + n);
  return best_correlation_lag_in_place(yc.data(), xc.data(), n, max_lag);
}

/// 100·std(a − b)/std(b), std with N − 1 and mean removed; b is a lane signal or a shared one.
template <class L, class B>
RTHS_INLINE L nrms_error_percent(const L* a, const B* b, std::size_t n) {
  L mean_d(0.0), mean_b(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    mean_d += a[i] - b[i];
    mean_b += L(b[i]);
  }
  mean_d = mean_d / static_cast<double>(n);
  mean_b = mean_b / static_cast<double>(n);
  L ss_d(0.0), ss_b(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const L d = a[i] - b[i] - mean_d;
    const L c = b[i] - mean_b;
    ss_d += d * d;
    ss_b += c * c;
  }
  return 100.0 * sqrt_of(ss_d / ss_b);  // the N − 1 factors cancel
}

/// 100·max|a − b|/max|b|.
template <class L, class B>
RTHS_INLINE L peak_error_percent(const L* a, const B* b, std::size_t n) {
  L peak_d(0.0), peak_b(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    peak_d = larger_of(peak_d, abs_of(a[i] - b[i]));
    peak_b = larger_of(peak_b, abs_of(L(b[i])));
  }
  return 100.0 * peak_d / peak_b;
}

/// J1–J9 of every lane: target x1, tracking signal, numerical x2 and x3 per lane and tick; the
/// reference floors shared (at least n values each). x1 and tracking are centred in place for
/// J1's lag search (after J2–J9 used them): the loop's logs are not needed after this.
template <class L>
RTHS_INLINE std::array<Criteria, LaneCount<L>::value> compute_in_place(L* x1, L* tracking, const L* x2, const L* x3,
                                                                        const double* r1, const double* r2,
                                                                        const double* r3, std::size_t n, double dt_s) {
  constexpr std::size_t W = LaneCount<L>::value;
  const L j[kNumCriteria - 1] = {nrms_error_percent(tracking, x1, n), peak_error_percent(tracking, x1, n),
                                 nrms_error_percent(tracking, r1, n), peak_error_percent(tracking, r1, n),
                                 nrms_error_percent(x2, r2, n),       nrms_error_percent(x3, r3, n),
                                 peak_error_percent(x2, r2, n),       peak_error_percent(x3, r3, n)};
  const L lag = best_correlation_lag_in_place(x1, tracking, n, kMaxCorrelationLag);
  std::array<Criteria, W> out;
  for (std::size_t i = 0; i < W; ++i) {
    out[i][0] = std::round(10000.0 * lane_of(lag, i) * dt_s) / 10.0;
    for (int c = 1; c < kNumCriteria; ++c) out[i][c] = lane_of(j[c - 1], i);
  }
  return out;
}

/// The same, leaving the signals as they are (on copies of x1 and tracking).
template <class L>
std::array<Criteria, LaneCount<L>::value> compute(const L* x1, const L* tracking, const L* x2, const L* x3,
                                                   const double* r1, const double* r2, const double* r3, std::size_t n,
                                                   double dt_s) {
  std::vector<L> x1c(x1, x1 + n), tc(tracking, tracking + n);
  return compute_in_place(x1c.data(), tc.data(), x2, x3, r1, r2, r3, n, dt_s);
}

}  // namespace rths::criteria
