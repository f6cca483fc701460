#include "rths/stats/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "rths/stats/statistic.hpp"

namespace rths {

double t_quantile_975(double dof) {
  return boost::math::quantile(boost::math::students_t(dof), 0.975);
}

BinomialBounds clopper_pearson_interval(std::uint64_t k, std::uint64_t n, double confidence) {
  using boost::math::binomial_distribution;
  BinomialBounds b;
  if (n == 0 || k > n) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double alpha = (1.0 - confidence) / 2.0;
  const auto trials = static_cast<double>(n), events = static_cast<double>(k);
  b.low = k == 0 ? 0.0 : binomial_distribution<>::find_lower_bound_on_p(trials, events, alpha);
  b.high = k == n ? 1.0 : binomial_distribution<>::find_upper_bound_on_p(trials, events, alpha);
  return b;
}

double clopper_pearson_upper(std::uint64_t k, std::uint64_t n, double confidence) {
  if (n == 0 || k > n) return std::numeric_limits<double>::quiet_NaN();
  if (k == n) return 1.0;
  return boost::math::binomial_distribution<>::find_upper_bound_on_p(static_cast<double>(n), static_cast<double>(k),
                                                                    1.0 - confidence);
}

double percentile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double w = pos - static_cast<double>(lo);
  return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

CriteriaStatistics criteria_statistics(std::span<const RunRecord> runs) {
  CriteriaStatistics s;
  std::vector<double> v;
  for (int j = 0; j < kNumCriteria; ++j) {
    v.clear();
    for (const auto& r : runs) {
      if (r.status == RunStatus::kOk) v.push_back(r.criteria[j]);
    }
    const SampleValues values(v);
    for (std::size_t k = 0; k < kRecordedStatistics; ++k) {
      s.values[k][static_cast<std::size_t>(j)] = values.statistic(recorded_statistics()[k]);
    }
  }
  return s;
}

SampleStatistics describe(std::span<const double> values) {
  const SampleValues v(values);
  const auto at = [&v](StatisticKind kind, double level = 0.0) { return v.statistic({kind, level}); };
  SampleStatistics s;
  s.count = v.count();
  s.mean = at(StatisticKind::kMean);
  s.std = at(StatisticKind::kStd);
  s.min = at(StatisticKind::kMin);
  s.p5 = at(StatisticKind::kPercentile, 5.0);
  s.p50 = at(StatisticKind::kPercentile, 50.0);
  s.p95 = at(StatisticKind::kPercentile, 95.0);
  s.max = at(StatisticKind::kMax);
  s.ci95_low = at(StatisticKind::kCi95Low);
  s.ci95_high = at(StatisticKind::kCi95High);
  return s;
}

SignedRankTest wilcoxon_signed_rank(std::span<const double> d) {
  SignedRankTest t;
  std::vector<double> magnitude;
  std::vector<bool> positive;
  std::vector<std::size_t> order;
  for (double x : d) {
    if (!std::isfinite(x) || x == 0.0) continue;
    order.push_back(magnitude.size());
    magnitude.push_back(std::fabs(x));
    positive.push_back(x > 0.0);
  }
  const std::size_t n = magnitude.size();
  t.nonzero = n;
  if (n == 0) {
    t.p_value = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return magnitude[i] < magnitude[j]; });
  double tie_term = 0.0;  // Σ (t³ − t) over groups of tied |d|
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && magnitude[order[j + 1]] == magnitude[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + j + 2);  // mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) t.w_plus += positive[order[k]] ? rank : 0.0;
    const auto group = static_cast<double>(j - i + 1);
    tie_term += group * group * group - group;
    i = j + 1;
  }
  const auto nd = static_cast<double>(n);
  if (n <= kWilcoxonExactMax && tie_term == 0.0) {
    // counts[w] = number of the 2^n sign assignments with W+ = w (ranks 1..n, integer sums).
    const std::size_t max_w = n * (n + 1) / 2;
    std::vector<double> counts(max_w + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t r = 1; r <= n; ++r) {
      for (std::size_t w = max_w; w >= r; --w) counts[w] += counts[w - r];
    }
    const auto w = static_cast<std::size_t>(t.w_plus);
    double below = 0.0, above = 0.0, total = 0.0;
    for (std::size_t k = 0; k <= max_w; ++k) {
      total += counts[k];
      below += k <= w ? counts[k] : 0.0;
      above += k >= w ? counts[k] : 0.0;
    }
    t.p_value = std::min(1.0, 2.0 * std::min(below, above) / total);
    t.exact = true;
    return t;
  }
  const double mean = nd * (nd + 1.0) / 4.0;
  const double variance = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  const double excess = t.w_plus - mean;
  if (variance <= 0.0) {
    t.p_value = 1.0;
    return t;
  }
  const double z = (std::fabs(excess) - 0.5) / std::sqrt(variance);
  t.p_value = z <= 0.0 ? 1.0 : std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), z)));
  return t;
}

MedianInterval median_interval_95(std::span<const double> values) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MedianInterval m{nan, nan, nan};
  if (v.empty()) return m;
  std::sort(v.begin(), v.end());
  m.median = percentile_sorted(v, 50.0);
  const std::size_t n = v.size();
  const boost::math::binomial_distribution<> b(static_cast<double>(n), 0.5);
  std::size_t k = 0;  // the largest k with P(B ≤ k − 1) ≤ 0.025
  while (k + 1 <= n / 2 && boost::math::cdf(b, static_cast<double>(k)) <= 0.025) ++k;
  if (k == 0) return m;
  m.low = v[k - 1];
  m.high = v[n - k];
  return m;
}

PairedComparison compare_paired(std::span<const double> a, std::span<const double> b) {
  PairedComparison c;
  std::vector<double> d;
  double better = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
    d.push_back(a[i] - b[i]);
    better += a[i] < b[i] ? 1.0 : (a[i] == b[i] ? 0.5 : 0.0);
  }
  c.count = d.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (d.empty()) {
    c.share_a_better = c.mean_difference = c.ci95_low = c.ci95_high = nan;
    c.median_difference = {nan, nan, nan};
    c.wilcoxon.p_value = nan;  // no pair: no test (a p-value of 0 would read as "certainly different")
    return c;
  }
  const SampleStatistics s = describe(d);
  c.median_difference = median_interval_95(d);
  c.wilcoxon = wilcoxon_signed_rank(d);
  c.share_a_better = better / static_cast<double>(d.size());
  c.mean_difference = s.mean;
  c.ci95_low = s.ci95_low;
  c.ci95_high = s.ci95_high;
  return c;
}

}  // namespace rths
