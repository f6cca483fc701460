#include "rths/simulation/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rths {
namespace {

/// Σ (a[i] − ma)(b[i] − mb) with four accumulators (keeps the loop pipelined without
/// -ffast-math).
double centred_dot(const double* a, double ma, const double* b, double mb, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += (a[i] - ma) * (b[i] - mb);
    s1 += (a[i + 1] - ma) * (b[i + 1] - mb);
    s2 += (a[i + 2] - ma) * (b[i + 2] - mb);
    s3 += (a[i + 3] - ma) * (b[i + 3] - mb);
  }
  for (; i < n; ++i) s0 += (a[i] - ma) * (b[i] - mb);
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
  // Work with both signals centred on their whole-run means (the correlation is invariant to
  // the shift; it limits cancellation). The window sums of lag ℓ differ from the whole-run sums
  // by at most max_lag terms, so only the cross term costs O(N) per lag, and nothing allocates.
  const double mx = mean(tracking);
  const double my = mean(target);
  const double* x = tracking.data();
  const double* y = target.data();
  double sx_all = 0.0, sxx_all = 0.0, sy_all = 0.0, syy_all = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx;
    const double dy = y[i] - my;
    sx_all += dx;
    sxx_all += dx * dx;
    sy_all += dy;
    syy_all += dy * dy;
  }
  int best = 0;
  double best_r = -std::numeric_limits<double>::infinity();
  for (int lag = 0; lag <= max_lag; ++lag) {
    const std::size_t l = static_cast<std::size_t>(lag);
    const std::size_t m = n - l;  // x[l..n), y[0..m)
    double sx = sx_all, sxx = sxx_all, sy = sy_all, syy = syy_all;
    for (std::size_t i = 0; i < l; ++i) {  // x[0..l) and y[m..n) fall out of the window
      const double dx = x[i] - mx;
      const double dy = y[m + i] - my;
      sx -= dx;
      sxx -= dx * dx;
      sy -= dy;
      syy -= dy * dy;
    }
    const double sxy = centred_dot(x + l, mx, y, my, m);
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
