#include "rths/stats/sensitivity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <fmt/core.h>
#include <limits>
#include <numeric>

#include "rths/stats/counter_random.hpp"
#include "rths/stats/statistics.hpp"
#include "rths/stats/summary.hpp"
#include "util/not_a_number.hpp"

namespace rths {
namespace {

double pearson(std::span<const double> x, std::span<const double> y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return kNaN;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

double p_value(double r, double dof) {
  if (!std::isfinite(r) || dof < 1) return kNaN;
  if (std::abs(r) >= 1.0) return 0.0;
  const double t = std::abs(r) * std::sqrt(dof / (1.0 - r * r));
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t(dof), t));
}

Cell fmt_num(double v) { return Cell::number(v, 3); }
Cell fmt_p(double v) { return Cell::p_value(v); }

}  // namespace

std::vector<double> ranks(std::span<const double> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = average;
    i = j + 1;
  }
  return r;
}

Correlation spearman(std::span<const double> x, std::span<const double> y) {
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    }
  }
  Correlation c;
  c.n = xs.size();
  if (c.n < 3) return {kNaN, kNaN, c.n};
  c.rho = pearson(ranks(xs), ranks(ys));
  c.p_value = p_value(c.rho, static_cast<double>(c.n) - 2.0);
  return c;
}

std::vector<Correlation> prcc(const std::vector<std::vector<double>>& parameters, std::span<const double> y) {
  const std::size_t p = parameters.size();
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < y.size(); ++i) {
    bool ok = std::isfinite(y[i]);
    for (const auto& x : parameters) ok = ok && std::isfinite(x[i]);
    if (ok) rows.push_back(i);
  }
  const std::size_t n = rows.size();
  std::vector<Correlation> out(p, Correlation{kNaN, kNaN, n});
  if (n < p + 3) return out;
  auto ranked = [&](std::span<const double> v) {
    std::vector<double> sel;
    for (auto i : rows) sel.push_back(v[i]);
    return ranks(sel);
  };
  std::vector<std::vector<double>> rx;
  for (const auto& x : parameters) rx.push_back(ranked(x));
  const std::vector<double> ry = ranked(y);
  for (std::size_t j = 0; j < p; ++j) {
    // Design matrix: intercept and the ranks of the other parameters.
    Eigen::MatrixXd z(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
    for (std::size_t r = 0; r < n; ++r) {
      z(static_cast<Eigen::Index>(r), 0) = 1.0;
      std::size_t col = 1;
      for (std::size_t k = 0; k < p; ++k) {
        if (k != j) z(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(col++)) = rx[k][r];
      }
    }
    const Eigen::Map<const Eigen::VectorXd> xj(rx[j].data(), static_cast<Eigen::Index>(n));
    const Eigen::Map<const Eigen::VectorXd> yv(ry.data(), static_cast<Eigen::Index>(n));
    const auto qr = z.colPivHouseholderQr();
    const Eigen::VectorXd ex = xj - z * qr.solve(xj);
    const Eigen::VectorXd ey = yv - z * qr.solve(yv);
    out[j].rho = pearson(std::span<const double>(ex.data(), n), std::span<const double>(ey.data(), n));
    out[j].p_value = p_value(out[j].rho, static_cast<double>(n) - 2.0 - static_cast<double>(p - 1));
  }
  return out;
}

std::vector<SobolIndices> sobol_indices(std::span<const double> f_a, std::span<const double> f_b,
                                        const std::vector<std::vector<double>>& f_ab, int bootstrap,
                                        std::uint64_t seed) {
  const std::size_t d = f_ab.size();
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < f_a.size(); ++r) {
    bool ok = std::isfinite(f_a[r]) && std::isfinite(f_b[r]);
    for (const auto& v : f_ab) ok = ok && std::isfinite(v[r]);
    if (ok) rows.push_back(r);
  }
  // Point estimates over a multiset of rows (indices into `rows`).
  auto estimate = [&](const std::vector<std::size_t>& use, std::vector<double>& first, std::vector<double>& total) {
    const double n = static_cast<double>(use.size());
    double mean = 0.0;
    for (auto k : use) mean += f_a[rows[k]] + f_b[rows[k]];
    mean /= 2.0 * n;
    double var = 0.0;
    for (auto k : use) var += std::pow(f_a[rows[k]] - mean, 2) + std::pow(f_b[rows[k]] - mean, 2);
    var /= 2.0 * n - 1.0;
    first.assign(d, kNaN);
    total.assign(d, kNaN);
    if (!(var > 0.0)) return;
    for (std::size_t i = 0; i < d; ++i) {
      double s1 = 0.0, st = 0.0;
      for (auto k : use) {
        const std::size_t r = rows[k];
        s1 += (f_b[r] - mean) * (f_ab[i][r] - f_a[r]);  // centred: invariant to an additive constant
        st += std::pow(f_a[r] - f_ab[i][r], 2);
      }
      first[i] = s1 / n / var;
      total[i] = st / (2.0 * n) / var;
    }
  };
  std::vector<SobolIndices> out(d);
  if (rows.size() < 2) {
    for (auto& s : out) s = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
    return out;
  }
  std::vector<std::size_t> all(rows.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::vector<double> first, total;
  estimate(all, first, total);
  std::vector<std::vector<double>> boot_first(d), boot_total(d);
  std::vector<std::size_t> pick(rows.size());
  for (int b = 0; b < bootstrap; ++b) {
    for (std::size_t k = 0; k < pick.size(); ++k) {
      const double u = counter_uniform(seed, static_cast<std::uint64_t>(b), k);
      pick[k] = std::min(pick.size() - 1, static_cast<std::size_t>(u * static_cast<double>(pick.size())));
    }
    std::vector<double> f1, ft;
    estimate(pick, f1, ft);
    for (std::size_t i = 0; i < d; ++i) {
      if (std::isfinite(f1[i])) boot_first[i].push_back(f1[i]);
      if (std::isfinite(ft[i])) boot_total[i].push_back(ft[i]);
    }
  }
  for (std::size_t i = 0; i < d; ++i) {
    std::sort(boot_first[i].begin(), boot_first[i].end());
    std::sort(boot_total[i].begin(), boot_total[i].end());
    out[i] = {first[i], percentile_sorted(boot_first[i], 2.5), percentile_sorted(boot_first[i], 97.5),
              total[i], percentile_sorted(boot_total[i], 2.5), percentile_sorted(boot_total[i], 97.5)};
  }
  return out;
}

std::vector<Table> sensitivity_tables(const ResultsFile& r, int bootstrap) {
  const std::size_t np = r.parameter_names.size();
  const std::size_t n = r.num_samples;
  // Only parameters that vary over the samples.
  std::vector<std::size_t> varying;
  for (std::size_t p = 0; p < np; ++p) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
      lo = std::min(lo, r.sample_values[i * np + p]);
      hi = std::max(hi, r.sample_values[i * np + p]);
    }
    if (hi > lo) varying.push_back(p);
  }
  std::vector<std::vector<double>> params;
  for (auto p : varying) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = r.sample_values[i * np + p];
    params.push_back(std::move(col));
  }
  Table corr;
  corr.title = fmt::format("Rank correlations of J with the plant parameters (Spearman; PRCC: partial rank correlation); {}",
                           provenance(r));
  corr.partial = !r.complete;
  corr.label = "tab:" + r.study_name + "-rank-correlations";
  corr.headers = {"controller", "case", "motion", "J", "parameter", "Spearman", "p", "PRCC", "p (PRCC)"};
  corr.latex_group_columns = 3;
  Table sobol;
  const bool saltelli = r.saltelli_base > 0 && !r.design_parameters.empty();
  const std::size_t base = r.saltelli_base;
  const std::size_t offset = n > 0 && r.nominal[0] == 1 ? 1 : 0;
  if (saltelli) {
    sobol.title = fmt::format("Sobol indices (Saltelli design, base N = {}, {} bootstrap resamples, 95 % percentile "
                              "intervals; first order on centred outputs); {}",
                              base, bootstrap, provenance(r));
    sobol.partial = !r.complete;
    sobol.label = "tab:" + r.study_name + "-sobol";
    sobol.headers = {"controller", "case", "motion", "J", "parameter", "S1", "S1 low", "S1 high", "ST", "ST low", "ST high"};
    sobol.latex_headers = {"", "", "", "J", "parameter", "$S_1$", "", "", "$S_T$", "", ""};
    sobol.latex_group_columns = 3;
    sobol.latex_intervals = {{6, "95 \\% interval"}, {9, "95 \\% interval"}};
  }
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        const auto& comb = r.combinations[r.combination_index(ci, k, m)];
        corr.group_starts.push_back(corr.rows.size());
        if (saltelli) sobol.group_starts.push_back(sobol.rows.size());
        for (int j = 0; j < kNumCriteria; ++j) {
          std::vector<double> y(n);
          for (std::size_t i = 0; i < n; ++i) y[i] = comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)];
          const auto partial = prcc(params, y);
          for (std::size_t v = 0; v < varying.size(); ++v) {
            const auto s = spearman(params[v], y);
            corr.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], fmt::format("J{}", j + 1),
                                 r.parameter_names[varying[v]], fmt_num(s.rho), fmt_p(s.p_value),
                                 fmt_num(partial[v].rho), fmt_p(partial[v].p_value)});
          }
          if (saltelli) {
            auto block = [&](std::size_t b) {
              return std::vector<double>(y.begin() + static_cast<long>(offset + b * base),
                                         y.begin() + static_cast<long>(offset + (b + 1) * base));
            };
            std::vector<std::vector<double>> f_ab;
            for (std::size_t i = 0; i < r.design_parameters.size(); ++i) f_ab.push_back(block(2 + i));
            const auto idx = sobol_indices(block(0), block(1), f_ab, bootstrap, static_cast<std::uint64_t>(j + 1));
            for (std::size_t i = 0; i < idx.size(); ++i) {
              sobol.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], fmt::format("J{}", j + 1),
                                    r.design_parameters[i], fmt_num(idx[i].first), fmt_num(idx[i].first_low),
                                    fmt_num(idx[i].first_high), fmt_num(idx[i].total), fmt_num(idx[i].total_low),
                                    fmt_num(idx[i].total_high)});
            }
          }
        }
      }
    }
  }
  std::vector<Table> out = {corr};
  if (saltelli) out.push_back(sobol);
  return out;
}

}  // namespace rths
