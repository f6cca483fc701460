// The ranking of a results file's controllers (`rths summary --rank Q [--rank-by mean|p95]`): per
// case and motion, the controllers ordered by a statistic of one run quantity (any J or margin),
// each with the statistic's 95 % interval, its failure share, and whether it differs
// significantly from the next one by the paired comparison of `--compare`.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rths/io/results_file.hpp"
#include "rths/io/table.hpp"
#include "rths/simulation/run_quantity.hpp"
#include "rths/stats/summary.hpp"

namespace rths {

enum class RankBy {
  kMean,  ///< the mean, with its Student-t 95 % interval; "vs next" by the paired-t interval of the mean difference
  kP95,   ///< the bad tail: p95 of a J, p5 of a margin, with its order-statistic 95 % interval; "vs next" by Wilcoxon p < 0.05
};

struct RankingOptions {
  RunQuantity quantity;  ///< what is ranked: better is lower for a J, higher for a margin
  RankBy by = RankBy::kMean;
  StatisticsRule rule;  ///< which runs a J is over (ok, or ok and force limit pooled)
};

/// One controller in one case and motion.
struct RankedController {
  std::string controller;
  std::size_t values = 0;        ///< runs whose quantity the statistic is over
  std::size_t runs = 0;          ///< runs done
  std::size_t not_ok = 0;        ///< runs done that did not finish ok
  double statistic = 0.0;        ///< mean or p95 (p5 for a margin); NaN without values
  double ci95_low = 0.0, ci95_high = 0.0;
  double failure_share = 0.0;    ///< not_ok / runs
  /// Against the next controller in the order (NaN for the last): pairs, mean of this − next,
  /// the paired-t 95 % interval of it, the Wilcoxon p-value and whether the difference is significant.
  std::size_t pairs_with_next = 0;
  double difference_to_next = 0.0, difference_ci95_low = 0.0, difference_ci95_high = 0.0, p_value_to_next = 0.0;
  bool significant_vs_next = false;
};

struct RankingGroup {
  std::string case_name, motion;
  std::vector<RankedController> order;  ///< best first; controllers without values last
};

/// The ranking of every case and motion of `r`.
std::vector<RankingGroup> rank_controllers(const ResultsFile& r, const RankingOptions& options);

/// The ranking as one table: case, motion, rank, controller, statistic, CI95 low, CI95 high,
/// runs used, failure share, difference to the next, its CI, p-value, significant.
Table ranking_table(const ResultsFile& r, const RankingOptions& options);

/// "mean" or "p95" (for a margin, "p5").
std::string rank_statistic_name(const RankingOptions& options);

}  // namespace rths
