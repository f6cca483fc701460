// The statistics of one criterion over a set of runs, declared once: their names as objectives,
// tables and files spell them ("mean", "p95", "cvar95", "ci95_low"), their table headers, what
// each computes, and the one function that computes them. `rths summary`'s columns, the
// tuner's objectives, the tuning file's datasets and its journal's record layout all read these
// declarations; adding a statistic is one entry in statistic_schema() plus its formula in
// compute_statistic.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rths {

enum class StatisticKind {
  kCount,       ///< number of finite values
  kMean,        ///< arithmetic mean, summed in the order given
  kStd,         ///< sample standard deviation (N − 1)
  kMin,         ///< smallest value
  kPercentile,  ///< percentile `level` in [0, 100], linear between order statistics (type 7)
  kMax,         ///< largest value
  kCvar,        ///< mean of the worst ceil((1 − level/100)·n) values, level in (0, 100)
  kCi95Low,     ///< lower end of the Student-t 95 % interval of the mean
  kCi95High,    ///< upper end of that interval
};

/// What a statistic is, once per kind.
struct StatisticInfo {
  StatisticKind kind;
  const char* name;         ///< as written in objectives and file names; for kinds with a level
                            ///< the prefix before it ("p" of "p95", "cvar" of "cvar95")
  const char* header;       ///< table header ("CI95 low"); for kinds with a level, the prefix
  const char* description;  ///< what it computes, for docs and dataset descriptions
  bool has_level;           ///< pNN and cvarNN
  bool in_objectives;       ///< usable as a term of a tuning objective
};

/// Every kind, in the order of StatisticKind.
std::span<const StatisticInfo> statistic_schema();
const StatisticInfo& statistic_info(StatisticKind kind);

/// One statistic: a kind and, for percentiles and cvar, its level.
struct Statistic {
  StatisticKind kind = StatisticKind::kMean;
  double level = 0.0;  ///< kPercentile: p in [0, 100]; kCvar: the level in (0, 100); else 0

  /// "mean", "p95", "p2.5", "cvar95", "ci95_low".
  std::string name() const;
  /// "mean", "p95", "CI95 low".
  std::string header() const;
  /// "95th percentile", "mean of the worst 5 %" ...
  std::string description() const;
  friend bool operator==(const Statistic&, const Statistic&) = default;
};

/// Parses a statistic's name ("mean", "p95", "cvar90", "std"). On failure returns nothing and,
/// when `why` is given, says what was expected (the known names, or the level's range).
std::optional<Statistic> parse_statistic(std::string_view name, std::string* why = nullptr);

/// The names the objectives accept, for messages: "mean, std, min, pNN, max or cvarNN".
std::string objective_statistics_text();

/// The finite values of one criterion over a set of runs, prepared once (sorted copy, sum in the
/// order given) so that many statistics of them cost one sort.
class SampleValues {
 public:
  /// NaN and infinite values are skipped; the others keep their order for the mean.
  explicit SampleValues(std::span<const double> values);
  std::size_t count() const { return sorted_.size(); }
  /// The statistic of the finite values; NaN when there are none (and, for std and the interval,
  /// when there are fewer than two).
  double statistic(const Statistic& s) const;

 private:
  std::vector<double> sorted_;
  double sum_ = 0.0;  ///< in the order given
};

/// The statistic of `values` (all finite, any order).
double compute_statistic(const Statistic& s, std::span<const double> values);

/// The columns of `rths summary`'s statistics table, after n and not ok, in order.
std::span<const Statistic> summary_statistics();

/// "mean, std, min, p5, p50, p95, max, CI95 low, CI95 high": the columns, for help texts.
std::string summary_statistics_text();

/// The statistics a tuning file records per criterion, in the order of its `statistics/` group
/// and of the tuning journal's records (mean, p50, p95, max, cvar95).
std::span<const Statistic> recorded_statistics();
inline constexpr std::size_t kRecordedStatistics = 5;

}  // namespace rths
