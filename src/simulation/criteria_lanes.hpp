// J1–J9 (docs/model.md §7) for any lane type (rths/numerics/lanes.hpp): criteria.cpp computes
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
#include "rths/numerics/lanes.hpp"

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
/// Ticks per block of the criteria (numerics version 4): each block's sums are formed in two
/// passes over its values, which stay in the cache, and then merged into the run's, so that a
/// run keeps only a block of its signals, never the whole record.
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
/// (tracking) with y[..N−ℓ] (target). The signals come block by block (kLagBlock ticks, in
/// order) and are centred on their first block's means into buffers of the search (the
/// correlation is invariant to the shift; a shift near the mean limits cancellation, and the
/// first block's is known before any cross term is added, where the whole run's is not). The
/// window sums of lag ℓ differ from the whole-run sums by at most max_lag terms, so only the
/// cross term Σ x[ℓ+i]·y[i] costs O(N) per lag: it is summed with one accumulator per lag, in
/// increasing i, in groups of kLagGroup lags — the same sums in every lane type. Nothing
/// allocates.
template <class L>
class LagSearch {
 public:
  static constexpr std::size_t kMaxLags = 64;

  explicit LagSearch(int max_lag) : max_lag_(static_cast<std::size_t>(max_lag)), lags_(max_lag_ + 1) {
    if (max_lag < 0 || lags_ > kMaxLags) throw std::invalid_argument("criteria: J1: lags 0 to 63");
    for (std::size_t l = 0; l < lags_; ++l) cross_[l] = L(0.0);
  }

  /// The ticks needed from y and x for the block at b0 of n ticks: the block's m and, of x, the
  /// block and the ticks after it that its lags reach.
  static std::size_t block_ticks(std::size_t b0, std::size_t n) { return n - b0 < kLagBlock ? n - b0 : kLagBlock; }
  std::size_t x_ticks(std::size_t b0, std::size_t n) const {
    const std::size_t m = block_ticks(b0, n);
    return n - b0 < m + max_lag_ ? n - b0 : m + max_lag_;
  }

  /// The block of ticks [b0, b0 + kLagBlock) ∩ [0, n) of the signals y and x (n ≥ max_lag + 2
  /// values each): y_block[j] = y[b0 + j] for j < block_ticks(b0, n), x_block[j] = x[b0 + j] for
  /// j < x_ticks(b0, n). Blocks are added in order, b0 = 0, kLagBlock, 2·kLagBlock, ...
  RTHS_INLINE void add_block(const L* y_block, const L* x_block, std::size_t b0, std::size_t n) {
    const std::size_t m = block_ticks(b0, n);
    const std::size_t x_len = x_ticks(b0, n);
    if (b0 == 0) {  // the shift: the first block's means
      mean_y_ = mean(y_block, m);
      mean_x_ = mean(x_block, m);
    }
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = b0 + j;
      x_[j] = x_block[j] - mean_x_;
      y_[j] = y_block[j] - mean_y_;
      add_to_window_sums(all_, x_[j], y_[j]);
      if (i < max_lag_) x_head_[i] = x_[j];
      if (i + max_lag_ >= n) y_tail_[i + max_lag_ - n] = y_[j];
    }
    for (std::size_t j = m; j < x_len; ++j) x_[j] = x_block[j] - mean_x_;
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
  L mean_y_{0.0}, mean_x_{0.0};                       // the shift: the first block's means
  WindowSums<L> all_;                                 // whole-run sums of the centred signals
  L cross_[kMaxLags];                                 // Σ x[ℓ+i]·y[i] per lag
  L y_[kLagBlock], x_[kLagBlock + kMaxLags - 1];      // the block, centred (x with the ticks after it)
  L x_head_[kMaxLags - 1], y_tail_[kMaxLags - 1];     // centred x's first and y's last max_lag ticks
};

/// J1's lag of a pair of whole signals (the sizes checked by the caller: n ≥ max_lag + 2).
template <class L>
L best_correlation_lag(const L* y, const L* x, std::size_t n, int max_lag) {
  LagSearch<L> search(max_lag);
  for (std::size_t b0 = 0; b0 < n; b0 += kLagBlock) search.add_block(y + b0, x + b0, b0, n);
  return search.best(n);
}

/// The sums of one NRMS and one peak criterion, 100·std(a − b)/std(b) and 100·max|a − b|/max|b|,
/// block by block (kLagBlock ticks from tick 0): a block's means, then its squares about them
/// (two passes over values in the cache), merged into the run's mean and sum of squares by the
/// pairwise update of Chan, Golub and LeVeque (M2 = M2_a + M2_b + δ²·n_a·n_b/n). Every function
/// here adds the same blocks in the same order, so RunCriteria, nrms_error_percent and
/// peak_error_percent give the same bits.
template <class L>
struct ErrorSums {
  L mean_d{0.0}, mean_b{0.0};  // the means of the ticks merged so far
  L m2_d{0.0}, m2_b{0.0};      // their Σ (v − mean)²
  L peak_d{0.0}, peak_b{0.0};
  std::size_t count = 0;       // ticks merged so far
  // The block being added.
  L block_sum_d{0.0}, block_sum_b{0.0}, block_ss_d{0.0}, block_ss_b{0.0};
  L block_mean_d{0.0}, block_mean_b{0.0};

  /// A tick of the block's first pass.
  template <class B>
  RTHS_INLINE void first_pass(const L& a, const B& b) {
    const L d = a - b;
    block_sum_d += d;
    block_sum_b += L(b);
    peak_d = larger_of(peak_d, abs_of(d));
    peak_b = larger_of(peak_b, abs_of(L(b)));
  }
  /// After the first pass over the block's m ticks.
  RTHS_INLINE void block_means(std::size_t m) {
    block_mean_d = block_sum_d / static_cast<double>(m);
    block_mean_b = block_sum_b / static_cast<double>(m);
  }
  /// A tick of the block's second pass.
  template <class B>
  RTHS_INLINE void second_pass(const L& a, const B& b) {
    const L d = a - b - block_mean_d;
    const L c = b - block_mean_b;
    block_ss_d += d * d;
    block_ss_b += c * c;
  }
  /// After the second pass: the block into the run's sums, and a fresh block.
  RTHS_INLINE void merge_block(std::size_t m) {
    if (count == 0) {
      mean_d = block_mean_d;
      mean_b = block_mean_b;
      m2_d = block_ss_d;
      m2_b = block_ss_b;
    } else {
      const double n_ab = static_cast<double>(count + m);
      const double weight = static_cast<double>(m) / n_ab;                             // n_b / n
      const double factor = static_cast<double>(count) * static_cast<double>(m) / n_ab;  // n_a·n_b / n
      const L delta_d = block_mean_d - mean_d;
      const L delta_b = block_mean_b - mean_b;
      mean_d += delta_d * weight;
      mean_b += delta_b * weight;
      m2_d += block_ss_d + delta_d * delta_d * factor;
      m2_b += block_ss_b + delta_b * delta_b * factor;
    }
    count += m;
    block_sum_d = block_sum_b = block_ss_d = block_ss_b = L(0.0);
  }
  /// The m ticks a[0..m), b[0..m) of the block that follows those merged so far.
  template <class B>
  RTHS_INLINE void add_block(const L* a, const B* b, std::size_t m) {
    for (std::size_t i = 0; i < m; ++i) first_pass(a[i], b[i]);
    block_means(m);
    for (std::size_t i = 0; i < m; ++i) second_pass(a[i], b[i]);
    merge_block(m);
  }
  RTHS_INLINE L nrms_percent() const { return 100.0 * sqrt_of(m2_d / m2_b); }
  RTHS_INLINE L peak_percent() const { return 100.0 * peak_d / peak_b; }
};

/// The sums of a and b (a lane signal or a shared one) over n ticks.
template <class L, class B>
RTHS_INLINE ErrorSums<L> error_sums(const L* a, const B* b, std::size_t n) {
  ErrorSums<L> e;
  for (std::size_t b0 = 0; b0 < n; b0 += kLagBlock) e.add_block(a + b0, b + b0, n - b0 < kLagBlock ? n - b0 : kLagBlock);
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
  return error_sums(a, b, n).peak_percent();
}

/// J1–J9 of every lane of a run of n ticks, as the ticks come: target x1, tracking signal,
/// numerical x2 and x3 per lane (add_tick, in order), the reference floors shared. The run keeps
/// the ticks of one block and the max lag after it (J1's cross terms reach that far); when
/// they are in, the block is added: J2–J9's two passes over it (ErrorSums) and J1's centring,
/// window sums and cross terms (LagSearch), while its values are in the cache. Every sum is
/// added in the order of nrms_error_percent, peak_error_percent and best_correlation_lag: the
/// same bits in every lane type, and a run's memory does not grow with its length.
template <class L>
class RunCriteria {
 public:
  static constexpr std::size_t W = LaneCount<L>::value;

  /// n ticks (n ≥ kMaxCorrelationLag + 2, checked by the caller before finish); r1–r3: the
  /// reference floors, n values each.
  RunCriteria(std::size_t n, const double* r1, const double* r2, const double* r3)
      : n_(n), reference_{r1, r2, r3}, search_(kMaxCorrelationLag) {}

  /// Tick k's values, k = 0, 1, ... in order.
  RTHS_INLINE void add_tick(const L& x1, const L& tracking, const L& x2, const L& x3) {
    held_[kX1][held_count_] = x1;
    held_[kTracking][held_count_] = tracking;
    held_[kX2][held_count_] = x2;
    held_[kX3][held_count_] = x3;
    if (++held_count_ == kHeld) add_first_block();
  }

  /// After add_tick of all n ticks: J1–J9 per lane.
  RTHS_INLINE std::array<Criteria, W> finish(double dt_s) {
    while (block0_ < n_) add_first_block();
    const L j[kNumCriteria - 1] = {target_.nrms_percent(), target_.peak_percent(), ref1_.nrms_percent(),
                                   ref1_.peak_percent(),   floor2_.nrms_percent(), floor3_.nrms_percent(),
                                   floor2_.peak_percent(), floor3_.peak_percent()};
    const L lag = search_.best(n_);
    std::array<Criteria, W> out;
    for (std::size_t i = 0; i < W; ++i) {
      out[i][0] = std::round(10000.0 * lane_of(lag, i) * dt_s) / 10.0;
      for (int c = 1; c < kNumCriteria; ++c) out[i][c] = lane_of(j[c - 1], i);
    }
    return out;
  }

 private:
  static constexpr std::size_t kX1 = 0, kTracking = 1, kX2 = 2, kX3 = 3;
  // A block and the max lag after it.
  static constexpr std::size_t kHeld = kLagBlock + static_cast<std::size_t>(kMaxCorrelationLag);

  /// Adds the first held block (its ticks, and the lags' after it, are held) and keeps the rest.
  RTHS_INLINE void add_first_block() {
    const std::size_t m = LagSearch<L>::block_ticks(block0_, n_);
    const L* x1 = held_[kX1];
    const L* tracking = held_[kTracking];
    const L* x2 = held_[kX2];
    const L* x3 = held_[kX3];
    const double* r1 = reference_[0] + block0_;
    const double* r2 = reference_[1] + block0_;
    const double* r3 = reference_[2] + block0_;
    for (std::size_t i = 0; i < m; ++i) {
      target_.first_pass(tracking[i], x1[i]);
      ref1_.first_pass(tracking[i], r1[i]);
      floor2_.first_pass(x2[i], r2[i]);
      floor3_.first_pass(x3[i], r3[i]);
    }
    for (auto* e : {&target_, &ref1_, &floor2_, &floor3_}) e->block_means(m);
    for (std::size_t i = 0; i < m; ++i) {
      target_.second_pass(tracking[i], x1[i]);
      ref1_.second_pass(tracking[i], r1[i]);
      floor2_.second_pass(x2[i], r2[i]);
      floor3_.second_pass(x3[i], r3[i]);
    }
    for (auto* e : {&target_, &ref1_, &floor2_, &floor3_}) e->merge_block(m);
    search_.add_block(x1, tracking, block0_, n_);
    // The ticks after the block move to the front.
    const std::size_t rest = held_count_ - m;
    for (auto& signal : held_) {
      for (std::size_t i = 0; i < rest; ++i) signal[i] = signal[m + i];
    }
    held_count_ = rest;
    block0_ += m;
  }

  std::size_t n_;
  std::array<const double*, 3> reference_;
  ErrorSums<L> target_, ref1_, floor2_, floor3_;  // tracking vs x1, tracking vs x_r1, x2 vs x_r2, x3 vs x_r3
  LagSearch<L> search_;
  L held_[4][kHeld];             // x1, tracking, x2, x3 of ticks block0_ .. block0_ + held_count_ − 1
  std::size_t held_count_ = 0;
  std::size_t block0_ = 0;       // the first held tick
};

/// J1–J9 of whole signals (n ≥ kMaxCorrelationLag + 2, checked by the caller).
template <class L>
std::array<Criteria, LaneCount<L>::value> compute(const L* x1, const L* tracking, const L* x2, const L* x3,
                                                   const double* r1, const double* r2, const double* r3, std::size_t n,
                                                   double dt_s) {
  RunCriteria<L> run(n, r1, r2, r3);
  for (std::size_t i = 0; i < n; ++i) run.add_tick(x1[i], tracking[i], x2[i], x3[i]);
  return run.finish(dt_s);
}

}  // namespace rths::criteria
