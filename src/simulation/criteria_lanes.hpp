// J1–J9 (docs/model.md §7) for any lane type (rths/simulation/lanes.hpp): criteria.cpp computes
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

/// acc[g] += Σ_i x[l0 + g + i]·y[i] for i in [0, m), g < G (G lags from l0; G = 0: g_count lags),
/// each lag's terms added in increasing i; x holds x_len values, and terms past them are outside
/// that lag's window.
template <std::size_t G, class L>
RTHS_INLINE void add_cross_terms(const L* y, const L* x, std::size_t m, std::size_t x_len, std::size_t l0,
                                 std::size_t g_count, L* acc) {
  const std::size_t groups = G > 0 ? G : g_count;
  // Every lag of the group has term i while l0 + groups − 1 + i < x_len.
  const std::size_t full_end = x_len >= l0 + groups ? x_len - (l0 + groups - 1) : 0;
  std::size_t i = 0;
  if constexpr (G > 0) {
    L a[G];
    for (std::size_t g = 0; g < G; ++g) a[g] = acc[g];
    const std::size_t stop = m < full_end ? m : full_end;
    for (; i < stop; ++i) {
      const L yi = y[i];
      const L* xi = x + l0 + i;
      for (std::size_t g = 0; g < G; ++g) a[g] += xi[g] * yi;
    }
    for (std::size_t g = 0; g < G; ++g) acc[g] = a[g];
  }
  for (; i < m; ++i) {
    for (std::size_t g = 0; g < groups; ++g) {
      if (l0 + g + i < x_len) acc[g] += x[l0 + g + i] * y[i];
    }
  }
}

/// Adds x[i] and y[i] of one tick to the whole-run sums.
template <class L>
RTHS_INLINE void add_to_window_sums(WindowSums<L>& s, const L& x, const L& y) {
  s.sx += x;
  s.sxx += x * x;
  s.sy += y;
  s.syy += y * y;
}

/// J1's lag search: the lag ℓ in 0..max_lag maximising the Pearson correlation of x[ℓ..]
/// (tracking) with y[..N−ℓ] (target), on the signals centred on their whole-run means (the
/// correlation is invariant to the shift; it limits cancellation). The signals are read block
/// by block (kLagBlock ticks, in order), each block centred into a buffer of the search, so the
/// signals are neither copied nor changed. The window sums of lag ℓ differ from the whole-run
/// sums by at most max_lag terms, so only the cross term Σ x[ℓ+i]·y[i] costs O(N) per lag: it is
/// summed with one accumulator per lag, in increasing i, in groups of kLagGroup lags — the same
/// sums in every lane type. Nothing allocates.
template <class L>
class LagSearch {
 public:
  static constexpr std::size_t kMaxLags = 64;

  /// mean_y, mean_x: the whole-run means of the two signals.
  LagSearch(int max_lag, const L& mean_y, const L& mean_x)
      : max_lag_(static_cast<std::size_t>(max_lag)), lags_(max_lag_ + 1), mean_y_(mean_y), mean_x_(mean_x) {
    if (max_lag < 0 || lags_ > kMaxLags) throw std::invalid_argument("criteria: J1: lags 0 to 63");
    for (std::size_t l = 0; l < lags_; ++l) cross_[l] = L(0.0);
  }

  /// The block of ticks [b0, b0 + kLagBlock) ∩ [0, n) of the signals y and x (n values each,
  /// n ≥ max_lag + 2): blocks are added in order, b0 = 0, kLagBlock, 2·kLagBlock, ...
  RTHS_INLINE void add_block(const L* y, const L* x, std::size_t b0, std::size_t n) {
    const std::size_t m = n - b0 < kLagBlock ? n - b0 : kLagBlock;
    const std::size_t x_len = n - b0 < m + max_lag_ ? n - b0 : m + max_lag_;  // x past the block, for the lags
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = b0 + j;
      x_[j] = x[i] - mean_x_;
      y_[j] = y[i] - mean_y_;
      add_to_window_sums(all_, x_[j], y_[j]);
      if (i < max_lag_) x_head_[i] = x_[j];
      if (i + max_lag_ >= n) y_tail_[i + max_lag_ - n] = y_[j];
    }
    for (std::size_t j = m; j < x_len; ++j) x_[j] = x[b0 + j] - mean_x_;
    std::size_t l0 = 0;
    for (; l0 + kLagGroup <= lags_; l0 += kLagGroup) add_cross_terms<kLagGroup>(y_, x_, m, x_len, l0, kLagGroup, cross_ + l0);
    if (l0 < lags_) add_cross_terms<0>(y_, x_, m, x_len, l0, lags_ - l0, cross_ + l0);
  }

  /// After every block of the n ticks: the best lag per lane (as a double).
  RTHS_INLINE L best(std::size_t n) const {
    L best(0.0);
    L best_r(-std::numeric_limits<double>::infinity());
    for (std::size_t l = 0; l < lags_; ++l) {
      const std::size_t m = n - l;  // x[l..n), y[0..m)
      L sx = all_.sx, sxx = all_.sxx, sy = all_.sy, syy = all_.syy;
      for (std::size_t i = 0; i < l; ++i) {  // x[0..l) and y[m..n) fall out of the window
        const L dx = x_head_[i];
        const L dy = y_tail_[max_lag_ - l + i];
        sx -= dx;
        sxx -= dx * dx;
        sy -= dy;
        syy -= dy * dy;
      }
      const L sxy = cross_[l];
      const double dm = static_cast<double>(m);
      const L cov = sxy - sx * sy / dm;
      const L var = (sxx - sx * sx / dm) * (syy - sy * sy / dm);
      const L r = select(var > 0.0, cov / sqrt_of(var), L(0.0));
      const auto better = r > best_r;
      best_r = select(better, r, best_r);
      best = select(better, L(static_cast<double>(l)), best);
    }
    return best;
  }

 private:
  std::size_t max_lag_, lags_;
  L mean_y_, mean_x_;
  WindowSums<L> all_;                                 // whole-run sums of the centred signals
  L cross_[kMaxLags];                                 // Σ x[ℓ+i]·y[i] per lag
  L y_[kLagBlock], x_[kLagBlock + kMaxLags - 1];      // the block, centred (x with the ticks after it)
  L x_head_[kMaxLags - 1], y_tail_[kMaxLags - 1];     // centred x's first and y's last max_lag ticks
};

/// J1's lag of a pair of whole signals (the sizes checked by the caller: n ≥ max_lag + 2).
template <class L>
L best_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag) {
  LagSearch<L> search(max_lag, mean(y, n), mean(x, n));
  for (std::size_t b0 = 0; b0 < n; b0 += kLagBlock) search.add_block(y, x, b0, n);
  return search.best(n);
}

/// The sums of one NRMS and one peak criterion, 100·std(a − b)/std(b) and 100·max|a − b|/max|b|,
/// accumulated tick by tick in two passes (means, then squares) exactly as nrms_error_percent
/// and peak_error_percent add them, so that RunCriteria's fused passes give the same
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

/// J1–J9 of every lane, in two passes over the run's signals: target x1, tracking signal,
/// numerical x2 and x3 per lane and tick, the reference floors shared. The first pass is
/// add_tick, one tick at a time in order — the loop calls it as it logs a tick, while the values
/// are in registers; finish() is the second, over the logged signals (read-only), block by
/// block: J2–J9's squares about the means, J1's centring and window sums, and the lag search's
/// cross terms on the block's centred values, so that each signal is read once more. Every sum
/// is added in the order of the two-pass definitions (nrms_error_percent, peak_error_percent,
/// best_correlation_lag): the same bits in every lane type.
template <class L>
class RunCriteria {
 public:
  static constexpr std::size_t W = LaneCount<L>::value;

  /// Tick i of the first pass (ticks in increasing order).
  RTHS_INLINE void add_tick(const L& x1, const L& tracking, const L& x2, const L& x3, double r1, double r2, double r3) {
    target_.first_pass(tracking, x1);
    ref1_.first_pass(tracking, r1);
    floor2_.first_pass(x2, r2);
    floor3_.first_pass(x3, r3);
    sum_tracking_ += tracking;
  }

  /// After add_tick of all n ticks (n ≥ kMaxCorrelationLag + 2, checked by the caller): the
  /// second pass over the same values (at least n each), J1–J9 per lane.
  RTHS_INLINE std::array<Criteria, W> finish(const L* x1, const L* tracking, const L* x2, const L* x3, const double* r1,
                                             const double* r2, const double* r3, std::size_t n, double dt_s) {
    for (auto* e : {&target_, &ref1_, &floor2_, &floor3_}) e->means(n);
    // J1's centring: mean(x1) is the target criterion's mean of b (the same sum).
    const L mean_x1 = target_.mean_b;
    const L mean_tracking = sum_tracking_ / static_cast<double>(n);
    LagSearch<L> search(kMaxCorrelationLag, mean_x1, mean_tracking);
    for (std::size_t b0 = 0; b0 < n; b0 += kLagBlock) {
      const std::size_t end = n - b0 < kLagBlock ? n : b0 + kLagBlock;
      for (std::size_t i = b0; i < end; ++i) {
        target_.second_pass(tracking[i], x1[i]);
        ref1_.second_pass(tracking[i], r1[i]);
        floor2_.second_pass(x2[i], r2[i]);
        floor3_.second_pass(x3[i], r3[i]);
      }
      search.add_block(x1, tracking, b0, n);  // the same ticks, while they are in the cache
    }
    const L j[kNumCriteria - 1] = {target_.nrms_percent(), target_.peak_percent(), ref1_.nrms_percent(),
                                   ref1_.peak_percent(),   floor2_.nrms_percent(), floor3_.nrms_percent(),
                                   floor2_.peak_percent(), floor3_.peak_percent()};
    const L lag = search.best(n);
    std::array<Criteria, W> out;
    for (std::size_t i = 0; i < W; ++i) {
      out[i][0] = std::round(10000.0 * lane_of(lag, i) * dt_s) / 10.0;
      for (int c = 1; c < kNumCriteria; ++c) out[i][c] = lane_of(j[c - 1], i);
    }
    return out;
  }

 private:
  ErrorSums<L> target_, ref1_, floor2_, floor3_;  // tracking vs x1, tracking vs x_r1, x2 vs x_r2, x3 vs x_r3
  L sum_tracking_{0.0};
};

/// J1–J9 of whole signals (n ≥ kMaxCorrelationLag + 2, checked by the caller).
template <class L>
std::array<Criteria, LaneCount<L>::value> compute(const L* x1, const L* tracking, const L* x2, const L* x3,
                                                   const double* r1, const double* r2, const double* r3, std::size_t n,
                                                   double dt_s) {
  RunCriteria<L> run;
  for (std::size_t i = 0; i < n; ++i) run.add_tick(x1[i], tracking[i], x2[i], x3[i], r1[i], r2[i], r3[i]);
  return run.finish(x1, tracking, x2, x3, r1, r2, r3, n, dt_s);
}

}  // namespace rths::criteria
