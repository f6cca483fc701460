#include "rths/stats/stability_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

Table stability_table(std::span<const StabilityGroup> groups, const std::string& title, const std::string& label,
                      bool partial) {
  Table t;
  t.title = title;
  t.label = label;
  t.headers = {"controller", "case", "plants", "unstable", "P unstable", "CI95 low", "CI95 high",
               "median stability_margin", "median delay_margin_ms"};
  t.latex_headers = {"controller", "case", "plants", "unstable", "$P$ unstable", "", "", "median $\\sigma$ (1/s)",
                     "median $\\tau_d$ (ms)"};
  t.latex_group_columns = 1;
  t.latex_intervals = {{5, "95 \\% CI"}};
  t.partial = partial;
  std::string previous;
  for (const StabilityGroup& g : groups) {
    if (t.rows.empty() || g.controller != previous) t.group_starts.push_back(t.rows.size());
    previous = g.controller;
    std::uint64_t plants = 0, unstable = 0;
    for (double s : g.stability_margin_per_s) {
      if (std::isnan(s)) continue;
      ++plants;
      unstable += s <= 0.0;
    }
    const auto ci = clopper_pearson_interval(unstable, plants);
    const double p = plants ? static_cast<double>(unstable) / static_cast<double>(plants) : std::nan("");
    const double delay = median_of(g.delay_margin_ms);
    t.rows.push_back({g.controller, g.case_name, Cell::integer(static_cast<std::int64_t>(plants)),
                      Cell::integer(static_cast<std::int64_t>(unstable)), Cell::probability(p), Cell::probability(ci.low),
                      Cell::probability(ci.high), Cell::number(median_of(g.stability_margin_per_s), 3),
                      std::isinf(delay) ? Cell(delay > 0 ? "inf" : "-inf") : Cell::number(delay, 3)});
  }
  return t;
}

}  // namespace rths
