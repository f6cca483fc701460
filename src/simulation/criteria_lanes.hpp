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

/// Σ x, Σ x², Σ y, Σ y² over the whole run (the lag search's windows start from them).
template <class L>
struct WindowSums {
  L sx{0.0}, sxx{0.0}, sy{0.0}, syy{0.0};
};

/// Lags per group of the cross-term pass: one accumulator per lag, so that a group keeps that
/// many independent add chains in flight (the adds' latency, not their count, bounds a
/// single chain) and reads y[i] once for all of them.
inline constexpr std::size_t kLagGroup = 10;
/// Ticks per block of the cross-term pass: the block of x and y stays in the L1 cache while
/// every lag group passes over it.
inline constexpr std::size_t kLagBlock = 256;

/// acc[g] += Σ_i x[l0 + g + i]·y[i] for i in [begin, end), g < G (G lags from l0), each lag's
/// terms added in increasing i; terms with l0 + g + i ≥ n are outside that lag's window.
template <std::size_t G, class L>
RTHS_INLINE void add_cross_terms(const L* y, const L* x, std::size_t n, std::size_t l0, std::size_t g_count,
                                 std::size_t begin, std::size_t end, L* acc) {
  const std::size_t groups = G > 0 ? G : g_count;
  // Every lag of the group has term i while l0 + groups − 1 + i < n.
  const std::size_t full_end = n >= l0 + groups ? n - (l0 + groups - 1) : 0;
  std::size_t i = begin;
  if constexpr (G > 0) {
    L a[G];
    for (std::size_t g = 0; g < G; ++g) a[g] = acc[g];
    const std::size_t stop = end < full_end ? end : full_end;
    for (; i < stop; ++i) {
      const L yi = y[i];
      const L* xi = x + l0 + i;
      for (std::size_t g = 0; g < G; ++g) a[g] += xi[g] * yi;
    }
    for (std::size_t g = 0; g < G; ++g) acc[g] = a[g];
  }
  for (; i < end; ++i) {
    for (std::size_t g = 0; g < groups; ++g) {
      if (l0 + g + i < n) acc[g] += x[l0 + g + i] * y[i];
    }
  }
}

/// Lag ℓ in 0..max_lag maximising the Pearson correlation of tracking[ℓ..] with target[..N−ℓ],
/// per lane (as a double), for signals already centred on their whole-run means (the
/// correlation is invariant to the shift; it limits cancellation), given their whole-run sums.
/// The window sums of lag ℓ differ from the whole-run sums by at most max_lag terms, so only the
/// cross term Σ x[ℓ+i]·y[i] costs O(N) per lag; it is summed with one accumulator per lag, in
/// increasing i, in blocks of kLagBlock ticks and groups of kLagGroup lags (the same sums in
/// every lane type). Nothing allocates. The sizes are checked by the caller.
template <class L>
RTHS_INLINE L best_centred_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag,
                                           const WindowSums<L>& all) {
  constexpr std::size_t kMaxLags = 64;
  const std::size_t lags = static_cast<std::size_t>(max_lag) + 1;
  if (lags > kMaxLags) throw std::invalid_argument("criteria: J1: at most 63 lags");
  L cross[kMaxLags];
  for (std::size_t l = 0; l < lags; ++l) cross[l] = L(0.0);
  for (std::size_t b0 = 0; b0 < n; b0 += kLagBlock) {
    const std::size_t b1 = b0 + kLagBlock < n ? b0 + kLagBlock : n;
    std::size_t l0 = 0;
    for (; l0 + kLagGroup <= lags; l0 += kLagGroup) add_cross_terms<kLagGroup>(y, x, n, l0, kLagGroup, b0, b1, cross + l0);
    if (l0 < lags) add_cross_terms<0>(y, x, n, l0, lags - l0, b0, b1, cross + l0);
  }
  L best(0.0);
  L best_r(-std::numeric_limits<double>::infinity());
  for (int lag = 0; lag <= max_lag; ++lag) {
    const std::size_t l = static_cast<std::size_t>(lag);
    const std::size_t m = n - l;  // x[l..n), y[0..m)
    L sx = all.sx, sxx = all.sxx, sy = all.sy, syy = all.syy;
    for (std::size_t i = 0; i < l; ++i) {  // x[0..l) and y[m..n) fall out of the window
      const L dx = x[i];
      const L dy = y[m + i];
      sx -= dx;
      sxx -= dx * dx;
      sy -= dy;
      syy -= dy * dy;
    }
    const L sxy = cross[l];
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

/// Adds x[i] and y[i] of one tick to the whole-run sums.
template <class L>
RTHS_INLINE void add_to_window_sums(WindowSums<L>& s, const L& x, const L& y) {
  s.sx += x;
  s.sxx += x * x;
  s.sy += y;
  s.syy += y * y;
}

/// Subtracts each signal's whole-run mean in place, then best_centred_correlation_lag.
template <class L>
RTHS_INLINE L best_correlation_lag_in_place(L* y, L* x, std::size_t n, int max_lag) {
  const L mx = mean(x, n);
  const L my = mean(y, n);
  WindowSums<L> all;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = x[i] - mx;
    y[i] = y[i] - my;
    add_to_window_sums(all, x[i], y[i]);
  }
  return best_centred_correlation_lag(y, x, n, max_lag, all);
}

/// The same on copies of the signals.
template <class L>
L best_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag) {
  std::vector<L> yc(y, y + n), xc(x, x + n);
  return best_correlation_lag_in_place(yc.data(), xc.data(), n, max_lag);
}

/// The sums of one NRMS and one peak criterion, 100·std(a − b)/std(b) and 100·max|a − b|/max|b|,
/// accumulated tick by tick in two passes (means, then squares) exactly as nrms_error_percent
/// and peak_error_percent add them, so that the fused passes of compute_in_place give the same
/// bits as those functions.
template <class L>
struct ErrorSums {
  L sum_d{0.0}, sum_b{0.0}, ss_d{0.0}, ss_b{0.0}, peak_d{0.0}, peak_b{0.0};
  L mean_d{0.0}, mean_b{0.0};

  template <class B>
  RTHS_INLINE void first_pass(const L& a, const B& b) {
    sum_d += a - b;
    sum_b += L(b);
    peak_d = larger_of(peak_d, abs_of(a - b));
    peak_b = larger_of(peak_b, abs_of(L(b)));
  }
  RTHS_INLINE void means(std::size_t n) {
    mean_d = sum_d / static_cast<double>(n);
    mean_b = sum_b / static_cast<double>(n);
  }
  template <class B>
  RTHS_INLINE void second_pass(const L& a, const B& b) {
    const L d = a - b - mean_d;
    const L c = b - mean_b;
    ss_d += d * d;
    ss_b += c * c;
  }
  RTHS_INLINE L nrms_percent() const { return 100.0 * sqrt_of(ss_d / ss_b); }
  RTHS_INLINE L peak_percent() const { return 100.0 * peak_d / peak_b; }
};

/// The sums of a and b (a lane signal or a shared one) over n ticks.
template <class L, class B>
RTHS_INLINE ErrorSums<L> error_sums(const L* a, const B* b, std::size_t n) {
  ErrorSums<L> e;
  for (std::size_t i = 0; i < n; ++i) e.first_pass(a[i], b[i]);
  e.means(n);
  for (std::size_t i = 0; i < n; ++i) e.second_pass(a[i], b[i]);
  return e;
}

/// 100·std(a − b)/std(b), std with N − 1 and mean removed (the N − 1 factors cancel).
template <class L, class B>
RTHS_INLINE L nrms_error_percent(const L* a, const B* b, std::size_t n) {
  return error_sums(a, b, n).nrms_percent();
}

/// 100·max|a − b|/max|b|.
template <class L, class B>
RTHS_INLINE L peak_error_percent(const L* a, const B* b, std::size_t n) {
  ErrorSums<L> e;
  for (std::size_t i = 0; i < n; ++i) e.first_pass(a[i], b[i]);
  return e.peak_percent();
}

/// J1–J9 of every lane: target x1, tracking signal, numerical x2 and x3 per lane and tick; the
/// reference floors shared (at least n values each). Two fused passes over the signals give
/// J2–J9 and the means and sums J1's lag search starts from; x1 and tracking are centred in place
/// in the second pass (after J2–J9 read them): the loop's logs are not needed after this.
template <class L>
RTHS_INLINE std::array<Criteria, LaneCount<L>::value> compute_in_place(L* x1, L* tracking, const L* x2, const L* x3,
                                                                        const double* r1, const double* r2,
                                                                        const double* r3, std::size_t n, double dt_s) {
  constexpr std::size_t W = LaneCount<L>::value;
  ErrorSums<L> target, ref1, floor2, floor3;  // tracking vs x1, tracking vs x_r1, x2 vs x_r2, x3 vs x_r3
  L sum_tracking(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    target.first_pass(tracking[i], x1[i]);
    ref1.first_pass(tracking[i], r1[i]);
    floor2.first_pass(x2[i], r2[i]);
    floor3.first_pass(x3[i], r3[i]);
    sum_tracking += tracking[i];
  }
  for (auto* e : {&target, &ref1, &floor2, &floor3}) e->means(n);
  // J1's centring: mean(x1) is the target criterion's mean of b (the same sum).
  const L mean_x1 = target.mean_b;
  const L mean_tracking = sum_tracking / static_cast<double>(n);
  WindowSums<L> all;
  for (std::size_t i = 0; i < n; ++i) {
    target.second_pass(tracking[i], x1[i]);
    ref1.second_pass(tracking[i], r1[i]);
    floor2.second_pass(x2[i], r2[i]);
    floor3.second_pass(x3[i], r3[i]);
    tracking[i] = tracking[i] - mean_tracking;
    x1[i] = x1[i] - mean_x1;
    add_to_window_sums(all, tracking[i], x1[i]);
  }
  const L j[kNumCriteria - 1] = {target.nrms_percent(), target.peak_percent(), ref1.nrms_percent(),
                                 ref1.peak_percent(),   floor2.nrms_percent(), floor3.nrms_percent(),
                                 floor2.peak_percent(), floor3.peak_percent()};
  const L lag = best_centred_correlation_lag(x1, tracking, n, kMaxCorrelationLag, all);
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
