#include "rths/stats/stability_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "rths/simulation/run_record.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {

double median_of(std::span<const double> values) {
  std::vector<double> v;
  for (double x : values) {
    if (!std::isnan(x)) v.push_back(x);
  }
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double h = 0.5 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  if (v[lo] == v[hi] || h == static_cast<double>(lo)) return v[lo];
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

namespace {

/// The distinct bases of a group's plants, most frequent first, "a / b".
std::string bases_text(std::span<const std::uint8_t> bases) {
  std::vector<std::pair<std::size_t, std::uint8_t>> counts;
  for (std::uint8_t b : bases) {
    if (b == margin_basis::kUnknown) continue;
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.second == b; });
    if (it == counts.end()) {
      counts.push_back({1, b});
    } else {
      ++it->first;
    }
  }
  std::stable_sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string out;
  for (const auto& c : counts) out += (out.empty() ? "" : " / ") + margin_basis_text(c.second);
  return out.empty() ? "unknown" : out;
}

std::vector<double> finite_or_ordered(std::span<const double> v) {
  std::vector<double> out;
  for (double x : v) {
    if (!std::isnan(x)) out.push_back(x);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Table stability_table(std::span<const StabilityGroup> groups, const std::string& title, const std::string& label,
                      bool partial) {
  bool tolerance = false;
  for (const StabilityGroup& g : groups) {
    for (double d : g.delay_tolerance_ms) tolerance = tolerance || !std::isnan(d);
  }
  Table t;
  t.title = title;
  t.label = label;
  t.headers = {"controller", "case", "plants", "analysis failed", "unstable", "P unstable", "CI95 low", "CI95 high",
               "median stability_margin", "median delay_margin_ms", "margin basis"};
  t.latex_headers = {"controller", "case", "plants", "failed", "unstable", "$P$ unstable", "", "",
                     "med. $\\sigma$ (1/s)", "med. $\\tau_d$ (ms)", "basis"};
  if (tolerance) {
    t.headers.insert(t.headers.end(), {"median delay_tolerance_ms", "p5 delay_tolerance_ms"});
    t.latex_headers.insert(t.latex_headers.end(), {"med. $\\tau_s$ (ms)", "5 \\% $\\tau_s$ (ms)"});
  }
  t.latex_group_columns = 1;
  t.latex_intervals = {{6, "95 \\% CI"}};
  t.partial = partial;
  std::string previous;
  bool any_failed = false;
  for (const StabilityGroup& g : groups) {
    if (t.rows.empty() || g.controller != previous) t.group_starts.push_back(t.rows.size());
    previous = g.controller;
    std::uint64_t analysed = 0, failed = 0, unstable = 0;
    for (double s : g.stability_margin_per_s) {
      if (std::isnan(s)) {
        ++failed;
        continue;
      }
      ++analysed;
      unstable += s <= 0.0;
    }
    const auto ci = clopper_pearson_interval(unstable, analysed);
    const double p = analysed ? static_cast<double>(unstable) / static_cast<double>(analysed) : std::nan("");
    const double delay = median_of(g.delay_margin_ms);
    std::vector<Cell> row = {g.controller, g.case_name, Cell::integer(static_cast<std::int64_t>(analysed + failed)),
                             Cell::integer(static_cast<std::int64_t>(failed)), Cell::integer(static_cast<std::int64_t>(unstable)),
                             Cell::probability(p), Cell::probability(ci.low), Cell::probability(ci.high),
                             Cell::number(median_of(g.stability_margin_per_s), 3),
                             std::isinf(delay) ? Cell(delay > 0 ? "inf" : "-inf") : Cell::number(delay, 3),
                             bases_text(g.margin_basis)};
    if (tolerance) {
      const std::vector<double> v = finite_or_ordered(g.delay_tolerance_ms);
      row.push_back(Cell::number(median_of(v), 3));
      row.push_back(Cell::number(v.empty() ? std::nan("") : percentile_sorted(v, 5.0), 3));
    }
    t.rows.push_back(std::move(row));
    any_failed = any_failed || failed > 0;
  }
  // LaTeX: the unstable count is in its probability (over the plants beside it); the failed
  // analyses' column only when there are some, the caption saying so otherwise (the page's width).
  t.latex_hidden_columns = {4};
  if (!any_failed) {
    t.latex_hidden_columns.insert(t.latex_hidden_columns.begin(), 3);
    t.latex_title = title + "; no plant's analysis failed";
  }
  return t;
}

}  // namespace rths
