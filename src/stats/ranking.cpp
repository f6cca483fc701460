#include "rths/stats/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/core.h>

#include "rths/stats/statistics.hpp"
#include "util/not_a_number.hpp"

namespace rths {
namespace {

/// The quantity of every sample of a combination, NaN where it does not count: a J only for the
/// runs that finished ok (or reached the force limit, pooled), a margin for every run done.
std::vector<double> values_of(const ResultsFile::Combination& c, std::size_t n, const RankingOptions& o) {
  std::vector<double> out(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    if (c.status[i] == kPendingStatus) continue;
    const bool ok = c.status[i] == static_cast<std::int8_t>(RunStatus::kOk) ||
                    (o.rule.include_not_ok && c.status[i] == static_cast<std::int8_t>(RunStatus::kForceLimit));
    switch (o.quantity.kind) {
      case RunQuantity::Kind::kCriterion:
        if (ok) out[i] = c.criteria[i * kNumCriteria + static_cast<std::size_t>(o.quantity.criterion)];
        break;
      case RunQuantity::Kind::kForceMargin: out[i] = c.force_margin[i]; break;
      case RunQuantity::Kind::kCommandMargin: out[i] = c.command_margin[i]; break;
      case RunQuantity::Kind::kStabilityMargin: out[i] = c.stability_margin_per_s[i]; break;
      case RunQuantity::Kind::kDelayMargin: out[i] = c.delay_margin_ms[i]; break;
      case RunQuantity::Kind::kDelayTolerance: out[i] = c.delay_tolerance_ms[i]; break;
    }
    if (!std::isfinite(out[i])) out[i] = kNaN;
  }
  return out;
}

/// The tail quantile (0.95 of a J, 0.05 of a margin) and its distribution-free 95 % interval from
/// order statistics: ranks n q ∓ 1.96 √(n q (1 − q)), rounded outwards (the normal approximation
/// to the binomial count below the quantile); NaN bounds where a rank falls outside 1..n.
void tail_quantile(std::vector<double> v, double q, RankedController& out) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  out.statistic = percentile_sorted(v, 100.0 * q);
  const double half = 1.96 * std::sqrt(n * q * (1.0 - q));
  const double lo = std::floor(n * q - half), hi = std::ceil(n * q + half) + 1.0;  // 1-based ranks
  out.ci95_low = lo >= 1.0 ? v[static_cast<std::size_t>(lo) - 1] : kNaN;
  out.ci95_high = hi <= n ? v[static_cast<std::size_t>(hi) - 1] : kNaN;
}

}  // namespace

std::string rank_statistic_name(const RankingOptions& options) {
  if (options.by == RankBy::kMean) return "mean";
  return options.quantity.higher_is_worse() ? "p95" : "p5";
}

std::vector<RankingGroup> rank_controllers(const ResultsFile& r, const RankingOptions& o) {
  const bool lower_is_better = o.quantity.higher_is_worse();
  std::vector<RankingGroup> groups;
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    for (std::size_t m = 0; m < r.motions.size(); ++m) {
      RankingGroup g{r.cases[k], r.motions[m], {}};
      std::vector<std::vector<double>> columns;
      for (std::size_t c = 0; c < r.controllers.size(); ++c) {
        const auto& comb = r.combinations[r.combination_index(c, k, m)];
        columns.push_back(values_of(comb, r.num_samples, o));
        RankedController e;
        e.controller = r.controllers[c];
        for (std::size_t i = 0; i < r.num_samples; ++i) {
          if (comb.status[i] == kPendingStatus) continue;
          ++e.runs;
          if (comb.status[i] != static_cast<std::int8_t>(RunStatus::kOk)) ++e.not_ok;
        }
        std::vector<double> finite;
        for (double v : columns.back()) {
          if (!std::isnan(v)) finite.push_back(v);
        }
        e.values = finite.size();
        e.failure_share = e.runs ? static_cast<double>(e.not_ok) / static_cast<double>(e.runs) : kNaN;
        if (finite.empty()) {
          e.statistic = e.ci95_low = e.ci95_high = kNaN;
        } else if (o.by == RankBy::kMean) {
          const auto s = describe(finite);
          e.statistic = s.mean;
          e.ci95_low = s.ci95_low;
          e.ci95_high = s.ci95_high;
        } else {
          tail_quantile(finite, lower_is_better ? 0.95 : 0.05, e);
        }
        g.order.push_back(e);
      }
      // Best first; the order of the file breaks ties; no values last.
      std::vector<std::size_t> order(g.order.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double x = g.order[a].statistic, y = g.order[b].statistic;
        if (std::isnan(x) || std::isnan(y)) return !std::isnan(x) && std::isnan(y);
        return lower_is_better ? x < y : x > y;
      });
      RankingGroup sorted{g.case_name, g.motion, {}};
      for (std::size_t i = 0; i < order.size(); ++i) {
        RankedController e = g.order[order[i]];
        e.difference_to_next = e.difference_ci95_low = e.difference_ci95_high = e.p_value_to_next = kNaN;
        if (i + 1 < order.size()) {
          const auto c = compare_paired(columns[order[i]], columns[order[i + 1]]);
          e.pairs_with_next = c.count;
          if (c.count > 0) {
            e.difference_to_next = c.mean_difference;
            e.difference_ci95_low = c.ci95_low;
            e.difference_ci95_high = c.ci95_high;
            e.p_value_to_next = c.wilcoxon.p_value;
          }
          e.significant_vs_next = o.by == RankBy::kMean ? (c.ci95_low > 0.0 || c.ci95_high < 0.0)
                                                        : (c.wilcoxon.p_value < 0.05);
        }
        sorted.order.push_back(e);
      }
      groups.push_back(std::move(sorted));
    }
  }
  return groups;
}

Table ranking_table(const ResultsFile& r, const RankingOptions& o) {
  r.require(o.quantity, "--rank " + o.quantity.name());
  const std::string q = o.quantity.name(), stat = rank_statistic_name(o);
  const std::string unit = o.quantity.unit() == "1" ? "" : " (" + o.quantity.unit() + ")";
  Table t;
  const std::string rule =
      o.quantity.kind == RunQuantity::Kind::kCriterion
          ? (o.rule.include_not_ok ? "over the runs that finished ok or at the force limit" : "over the runs that finished ok")
          : "over every run done";
  const std::string test = o.by == RankBy::kMean
                               ? "significant: the paired-t 95 % interval of the mean difference excludes 0"
                               : "significant: two-sided Wilcoxon signed-rank p < 0.05 on the paired differences";
  t.title = fmt::format("Ranking by {} of {}{} {} ({} is better), per case and motion; {}; failure share: runs not ok / "
                        "runs; vs next: the paired comparison with the controller ranked below ({} samples, seed {})",
                        stat, q, unit, rule, o.quantity.higher_is_worse() ? "lower" : "higher", test, r.num_samples,
                        r.seed);
  t.label = "tab:" + r.study_name + "-rank-" + q;
  t.headers = {"case", "motion", "rank", "controller", stat + " " + q, "CI95 low", "CI95 high", "runs used",
               "failure share", "diff to next", "diff CI95 low", "diff CI95 high", "Wilcoxon p", "significant"};
  t.latex_headers = {"case", "motion", "rank", "controller", stat, "", "", "runs", "failures", "to next", "", "",
                     "Wilcoxon $p$", "sig."};
  t.latex_group_columns = 2;
  t.latex_intervals = {{5, "95 \\% CI"}};
  t.latex_plus_minus = {9};      // the difference to the next as value ± half its (symmetric) t interval
  t.latex_hidden_columns = {7};  // runs used: the caption's n less the failures
  t.partial = !r.complete;
  for (const auto& g : rank_controllers(r, o)) {
    t.group_starts.push_back(t.rows.size());
    for (std::size_t i = 0; i < g.order.size(); ++i) {
      const auto& e = g.order[i];
      const int d = std::isfinite(e.ci95_high - e.ci95_low) ? decimals_for_uncertainty(0.5 * (e.ci95_high - e.ci95_low), 2) : 3;
      const bool last = i + 1 == g.order.size();
      t.rows.push_back({g.case_name, g.motion, Cell::integer(static_cast<std::int64_t>(i + 1)), e.controller,
                        Cell::number(e.statistic, d), Cell::number(e.ci95_low, d), Cell::number(e.ci95_high, d),
                        Cell::integer(static_cast<std::int64_t>(e.values)), Cell::number(e.failure_share, 3),
                        Cell::number(e.difference_to_next, d), Cell::number(e.difference_ci95_low, d),
                        Cell::number(e.difference_ci95_high, d), Cell::number(e.p_value_to_next, 3),
                        last ? "-" : (e.significant_vs_next ? "yes" : "no")});
    }
  }
  return t;
}

}  // namespace rths
