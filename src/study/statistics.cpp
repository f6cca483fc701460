#include "rths/study/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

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

SampleStatistics describe(std::span<const double> values) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  SampleStatistics s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.count = v.size();
  if (v.empty()) {
    s.mean = s.std = s.min = s.p5 = s.p50 = s.p95 = s.max = s.ci95_low = s.ci95_high = nan;
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.min = v.front();
  s.max = v.back();
  s.p5 = percentile_sorted(v, 5.0);
  s.p50 = percentile_sorted(v, 50.0);
  s.p95 = percentile_sorted(v, 95.0);
  if (v.size() < 2) {
    s.std = s.ci95_low = s.ci95_high = nan;
    return s;
  }
  const double n = static_cast<double>(v.size());
  s.std = std::sqrt(ss / (n - 1.0));
  const double half = t_quantile_975(n - 1.0) * s.std / std::sqrt(n);
  s.ci95_low = s.mean - half;
  s.ci95_high = s.mean + half;
  return s;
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
    return c;
  }
  const SampleStatistics s = describe(d);
  c.share_a_better = better / static_cast<double>(d.size());
  c.mean_difference = s.mean;
  c.ci95_low = s.ci95_low;
  c.ci95_high = s.ci95_high;
  return c;
}

}  // namespace rths
