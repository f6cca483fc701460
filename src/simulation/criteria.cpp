#include "rths/simulation/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rths {
namespace {

/// Σ a[i]·b[i] with four accumulators (keeps the loop pipelined without -ffast-math).
double dot(const double* a, const double* b, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

double mean(std::span<const double> v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void require_same_length(std::span<const double> a, std::span<const double> b, const char* what) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(std::string("criteria: ") + what + ": lengths " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                " differ");
  }
  if (a.size() < 2) throw std::invalid_argument(std::string("criteria: ") + what + ": fewer than 2 samples");
}

}  // namespace

int best_correlation_lag(std::span<const double> target, std::span<const double> tracking,
                         int max_lag) {
  require_same_length(target, tracking, "J1");
  const std::size_t n = target.size();
  if (max_lag < 0 || static_cast<std::size_t>(max_lag) + 2 > n) {
    throw std::invalid_argument("criteria: J1: " + std::to_string(n) +
                                " samples are too few for lags up to " + std::to_string(max_lag));
  }
  // Centre both signals once (the correlation is invariant to it; it limits cancellation),
  // then window sums come from prefix sums and only Σxy costs O(N) per lag.
  const double mx = mean(tracking);
  const double my = mean(target);
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = tracking[i] - mx;
    y[i] = target[i] - my;
  }
  std::vector<double> px(n + 1, 0.0), pxx(n + 1, 0.0), py(n + 1, 0.0), pyy(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    px[i + 1] = px[i] + x[i];
    pxx[i + 1] = pxx[i] + x[i] * x[i];
    py[i + 1] = py[i] + y[i];
    pyy[i + 1] = pyy[i] + y[i] * y[i];
  }
  int best = 0;
  double best_r = -std::numeric_limits<double>::infinity();
  for (int lag = 0; lag <= max_lag; ++lag) {
    const std::size_t l = static_cast<std::size_t>(lag);
    const std::size_t m = n - l;  // x[l..n), y[0..m)
    const double sx = px[n] - px[l];
    const double sxx = pxx[n] - pxx[l];
    const double sy = py[m];
    const double syy = pyy[m];
    const double sxy = dot(x.data() + l, y.data(), m);
    const double dm = static_cast<double>(m);
    const double cov = sxy - sx * sy / dm;
    const double var = (sxx - sx * sx / dm) * (syy - sy * sy / dm);
    const double r = var > 0.0 ? cov / std::sqrt(var) : 0.0;
    if (r > best_r) {
      best_r = r;
      best = lag;
    }
  }
  return best;
}

double nrms_error_percent(std::span<const double> a, std::span<const double> b) {
  require_same_length(a, b, "NRMS");
  const std::size_t n = a.size();
  double mean_d = 0.0, mean_b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_d += a[i] - b[i];
    mean_b += b[i];
  }
  mean_d /= static_cast<double>(n);
  mean_b /= static_cast<double>(n);
  double ss_d = 0.0, ss_b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = a[i] - b[i] - mean_d;
    const double c = b[i] - mean_b;
    ss_d += d * d;
    ss_b += c * c;
  }
  return 100.0 * std::sqrt(ss_d / ss_b);  // the N − 1 factors cancel
}

double peak_error_percent(std::span<const double> a, std::span<const double> b) {
  require_same_length(a, b, "peak");
  double peak_d = 0.0, peak_b = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    peak_d = std::max(peak_d, std::abs(a[i] - b[i]));
    peak_b = std::max(peak_b, std::abs(b[i]));
  }
  return 100.0 * peak_d / peak_b;
}

Criteria compute_criteria(const CriteriaSignals& s, double dt_s) {
  Criteria c;
  const int lag = best_correlation_lag(s.target_m, s.tracking_m);
  c[0] = std::round(10000.0 * lag * dt_s) / 10.0;
  c[1] = nrms_error_percent(s.tracking_m, s.target_m);
  c[2] = peak_error_percent(s.tracking_m, s.target_m);
  c[3] = nrms_error_percent(s.tracking_m, s.reference1_m);
  c[4] = peak_error_percent(s.tracking_m, s.reference1_m);
  c[5] = nrms_error_percent(s.numerical2_m, s.reference2_m);
  c[6] = nrms_error_percent(s.numerical3_m, s.reference3_m);
  c[7] = peak_error_percent(s.numerical2_m, s.reference2_m);
  c[8] = peak_error_percent(s.numerical3_m, s.reference3_m);
  return c;
}

}  // namespace rths
