// Room stats/ (statistic.hpp, statistics.hpp, summary.hpp, sensitivity.hpp, counter_random.hpp, stability_table.hpp):
// the numbers a paper reports from a results file — descriptive statistics, paired comparisons, exceedance
// shares, sensitivity indices — and the content of `rths summary`'s tables; plus the
// counter-based randomness that sampling and the bootstrap draw from. It reads io's results
// files and uses no room above it.
//
// Descriptive statistics of J over a campaign's samples, and paired comparisons of controllers.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "rths/simulation/run_record.hpp"
#include "rths/stats/statistic.hpp"

namespace rths {

struct SampleStatistics {
  std::size_t count = 0;  ///< finite values used
  double mean = 0.0, std = 0.0, min = 0.0, p5 = 0.0, p50 = 0.0, p95 = 0.0, max = 0.0;
  double ci95_low = 0.0, ci95_high = 0.0;  ///< 95 % confidence interval of the mean (Student t)
};

/// The recorded statistics (recorded_statistics(): mean, p50, p95, max, cvar95) of every
/// criterion over a set of runs, the ones that finished ok pooled: what the tuning file and its
/// journal keep per evaluation.
struct CriteriaStatistics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// values[s][j]: recorded_statistics()[s] of criterion j (0 = J1).
  std::array<std::array<double, kNumCriteria>, kRecordedStatistics> values = nan_values();

 private:
  static constexpr std::array<std::array<double, kNumCriteria>, kRecordedStatistics> nan_values() {
    std::array<std::array<double, kNumCriteria>, kRecordedStatistics> v{};
    for (auto& row : v) row.fill(kNaN);
    return v;
  }
};

/// The recorded statistics of each criterion over the runs that finished ok (the rule of every
/// table: docs/model.md §9), their finite values in the order given.
CriteriaStatistics criteria_statistics(std::span<const RunRecord> runs);

/// Percentile p in [0, 100] of sorted values, linear interpolation between order statistics
/// (the "linear" / type-7 definition, numpy's default).
double percentile_sorted(std::span<const double> sorted, double p);

/// Statistics of the finite values (NaN entries are skipped). std uses N − 1. With fewer than
/// two values, std and the interval are NaN.
SampleStatistics describe(std::span<const double> values);

/// Wilcoxon's signed-rank test of paired differences d (H0: symmetric about 0), two-sided.
/// Zero differences are dropped (Wilcoxon's convention) and tied |d| get their mean rank.
/// Exact null distribution of W+ (enumerated by counting) when at most kWilcoxonExactMax
/// nonzero differences remain and none tie; otherwise the normal approximation with the tie
/// correction of the variance, n(n+1)(2n+1)/24 − Σ(t³ − t)/48, and a continuity correction of
/// 1/2 (Hollander, Wolfe & Chicken, Nonparametric Statistical Methods, 3rd ed., §3.1).
struct SignedRankTest {
  std::size_t nonzero = 0;  ///< differences used (zeros dropped)
  double w_plus = 0.0;      ///< sum of the ranks of the positive differences
  double p_value = 0.0;     ///< two-sided; NaN without a nonzero difference
  bool exact = false;       ///< exact distribution (true) or normal approximation
};
inline constexpr std::size_t kWilcoxonExactMax = 50;
SignedRankTest wilcoxon_signed_rank(std::span<const double> d);

/// Distribution-free 95 % interval of a median from order statistics: [x_(k), x_(n+1−k)] with
/// the largest k such that P(Binomial(n, 1/2) ≤ k − 1) ≤ 0.025 (coverage ≥ 95 %; the sign
/// test's interval). NaN bounds for n < 6, where no such k exists.
struct MedianInterval {
  double median = 0.0, low = 0.0, high = 0.0;
};
MedianInterval median_interval_95(std::span<const double> values);

struct PairedComparison {
  std::size_t count = 0;          ///< samples where both are finite
  double share_a_better = 0.0;    ///< fraction with a < b (lower J is better), ties count half
  double mean_difference = 0.0;   ///< mean of a − b
  double ci95_low = 0.0, ci95_high = 0.0;  ///< paired-t 95 % interval of the mean difference
  MedianInterval median_difference;        ///< median of a − b and its order-statistic 95 % interval
  SignedRankTest wilcoxon;                 ///< signed-rank test of a − b
};

/// a[i] and b[i] belong to the same sample; pairs with a NaN are skipped.
PairedComparison compare_paired(std::span<const double> a, std::span<const double> b);

/// Exact (Clopper–Pearson) confidence bounds for a binomial share: `k` events in `n` independent
/// trials (Boost.Math's beta quantiles; no normal approximation).
struct BinomialBounds {
  double low = 0.0, high = 1.0;
};
/// Two-sided interval at `confidence` (e.g. 0.95: 0 of 64 gives [0, 0.0560]).
BinomialBounds clopper_pearson_interval(std::uint64_t k, std::uint64_t n, double confidence = 0.95);
/// One-sided upper bound at `confidence`: the share is below it with that confidence (0 of 64
/// at 0.95 gives 0.0457).
double clopper_pearson_upper(std::uint64_t k, std::uint64_t n, double confidence = 0.95);

/// Two-sided 95 % Student-t quantile for `dof` degrees of freedom (Boost.Math).
double t_quantile_975(double dof);

}  // namespace rths
