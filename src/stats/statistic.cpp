#include "rths/stats/statistic.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "rths/stats/statistics.hpp"
#include "util/not_a_number.hpp"

namespace rths {
namespace {

constexpr std::array<StatisticInfo, 9> kSchema = {{
    {StatisticKind::kCount, "count", "n", "number of finite values", false, false},
    {StatisticKind::kMean, "mean", "mean", "mean", false, true},
    {StatisticKind::kStd, "std", "std", "sample standard deviation (N - 1)", false, true},
    {StatisticKind::kMin, "min", "min", "minimum", false, true},
    {StatisticKind::kPercentile, "p", "p", "percentile (linear between order statistics, numpy's default)", true, true},
    {StatisticKind::kMax, "max", "max", "maximum", false, true},
    {StatisticKind::kCvar, "cvar", "cvar", "conditional value at risk: the mean of the worst ceil((1 - NN/100) n) values",
     true, true},
    {StatisticKind::kCi95Low, "ci95_low", "CI95 low", "lower end of the Student-t 95 % interval of the mean", false, false},
    {StatisticKind::kCi95High, "ci95_high", "CI95 high", "upper end of the Student-t 95 % interval of the mean", false,
     false},
}};

constexpr bool schema_in_kind_order() {
  for (std::size_t i = 0; i < kSchema.size(); ++i) {
    if (static_cast<std::size_t>(kSchema[i].kind) != i) return false;
  }
  return true;
}
static_assert(schema_in_kind_order(), "kSchema lists the kinds in the order of StatisticKind");

std::string level_text(double level) { return fmt::format("{}", level); }

bool level_in_range(StatisticKind kind, double level) {
  return kind == StatisticKind::kPercentile ? level >= 0.0 && level <= 100.0 : level > 0.0 && level < 100.0;
}

/// Half-width of the Student-t 95 % interval of the mean; NaN below two values.
double ci95_half_width(std::span<const double> sorted, double mean, double* std_out) {
  if (sorted.size() < 2) {
    *std_out = kNaN;
    return kNaN;
  }
  double ss = 0.0;
  for (double x : sorted) ss += (x - mean) * (x - mean);
  const double n = static_cast<double>(sorted.size());
  *std_out = std::sqrt(ss / (n - 1.0));
  return t_quantile_975(n - 1.0) * *std_out / std::sqrt(n);
}

}  // namespace

std::span<const StatisticInfo> statistic_schema() { return kSchema; }

const StatisticInfo& statistic_info(StatisticKind kind) { return kSchema[static_cast<std::size_t>(kind)]; }

std::string Statistic::name() const {
  const StatisticInfo& info = statistic_info(kind);
  return info.has_level ? info.name + level_text(level) : info.name;
}

std::string Statistic::header() const {
  const StatisticInfo& info = statistic_info(kind);
  return info.has_level ? info.header + level_text(level) : info.header;
}

std::string Statistic::description() const {
  const StatisticInfo& info = statistic_info(kind);
  if (kind == StatisticKind::kPercentile) return fmt::format("percentile {} (linear between order statistics)", level_text(level));
  if (kind == StatisticKind::kCvar) return fmt::format("mean of the worst {} % (cvar{})", level_text(100.0 - level), level_text(level));
  return info.description;
}

std::optional<Statistic> parse_statistic(std::string_view name, std::string* why) {
  for (const StatisticInfo& info : kSchema) {
    const std::string_view prefix = info.name;
    if (!info.has_level) {
      if (name == prefix) return Statistic{info.kind, 0.0};
      continue;
    }
    if (name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = name.substr(prefix.size());
    double level = 0.0;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), level);
    if (rest.empty() || ec != std::errc() || end != rest.data() + rest.size()) {
      // "p" alone, or a name that merely starts like one ("pmax"): not this statistic.
      if (rest.empty() || !std::isdigit(static_cast<unsigned char>(rest.front()))) continue;
      if (why) *why = fmt::format("a number after '{}', e.g. {}95", prefix, prefix);
      return std::nullopt;
    }
    if (!level_in_range(info.kind, level)) {
      if (why) *why = info.kind == StatisticKind::kPercentile ? "a percentile in [0, 100]" : "a cvar level in (0, 100)";
      return std::nullopt;
    }
    return Statistic{info.kind, level};
  }
  if (why) *why = objective_statistics_text();
  return std::nullopt;
}

std::string objective_statistics_text() {
  std::vector<std::string> names;
  for (const StatisticInfo& info : kSchema) {
    if (info.in_objectives) names.push_back(info.has_level ? std::string(info.name) + "NN" : info.name);
  }
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

SampleValues::SampleValues(std::span<const double> values) {
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    sorted_.push_back(x);
    sum_ += x;
  }
  std::sort(sorted_.begin(), sorted_.end());
}

double SampleValues::statistic(const Statistic& s) const {
  if (s.kind == StatisticKind::kCount) return static_cast<double>(sorted_.size());
  if (sorted_.empty()) return kNaN;
  const double mean = sum_ / static_cast<double>(sorted_.size());
  double std_dev = kNaN;
  switch (s.kind) {
    case StatisticKind::kCount: break;
    case StatisticKind::kMean: return mean;
    case StatisticKind::kStd: ci95_half_width(sorted_, mean, &std_dev); return std_dev;
    case StatisticKind::kMin: return sorted_.front();
    case StatisticKind::kPercentile: return percentile_sorted(sorted_, s.level);
    case StatisticKind::kMax: return sorted_.back();
    case StatisticKind::kCvar: {
      const double n = static_cast<double>(sorted_.size());
      const auto tail = static_cast<std::size_t>(std::max(1.0, std::ceil((1.0 - s.level / 100.0) * n - 1e-9)));
      double sum = 0.0;
      for (std::size_t i = sorted_.size() - tail; i < sorted_.size(); ++i) sum += sorted_[i];
      return sum / static_cast<double>(tail);
    }
    case StatisticKind::kCi95Low: return mean - ci95_half_width(sorted_, mean, &std_dev);
    case StatisticKind::kCi95High: return mean + ci95_half_width(sorted_, mean, &std_dev);
  }
  return kNaN;
}

double compute_statistic(const Statistic& s, std::span<const double> values) { return SampleValues(values).statistic(s); }

std::span<const Statistic> summary_statistics() {
  static const std::array<Statistic, 9> columns = {{{StatisticKind::kMean, 0.0},
                                                    {StatisticKind::kStd, 0.0},
                                                    {StatisticKind::kMin, 0.0},
                                                    {StatisticKind::kPercentile, 5.0},
                                                    {StatisticKind::kPercentile, 50.0},
                                                    {StatisticKind::kPercentile, 95.0},
                                                    {StatisticKind::kMax, 0.0},
                                                    {StatisticKind::kCi95Low, 0.0},
                                                    {StatisticKind::kCi95High, 0.0}}};
  return columns;
}

std::string summary_statistics_text() {
  std::string out;
  for (const Statistic& s : summary_statistics()) out += (out.empty() ? "" : ", ") + s.header();
  return out;
}

std::span<const Statistic> recorded_statistics() {
  static const std::array<Statistic, kRecordedStatistics> recorded = {{{StatisticKind::kMean, 0.0},
                                                                       {StatisticKind::kPercentile, 50.0},
                                                                       {StatisticKind::kPercentile, 95.0},
                                                                       {StatisticKind::kMax, 0.0},
                                                                       {StatisticKind::kCvar, 95.0}}};
  return recorded;
}

}  // namespace rths
