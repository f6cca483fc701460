// The objective of a robust tuning (`[tune] objective`): a weighted sum of statistics of single
// criteria over a set of runs, to be minimised, e.g.
//
//     "p95(J4)"                     the 95th percentile of J4
//     "mean(J2) + 0.5*p95(J4)"      a weighted sum
//
// Statistics: those of stats/statistic.hpp marked for objectives — mean(J), std(J), min(J),
// pNN(J) (percentile NN in [0, 100], as `rths summary` computes them: linear interpolation
// between order statistics), max(J), cvarNN(J) (the mean of the worst ceil((1 − NN/100)·n)
// values, the conditional value at risk at level NN). Weights are finite numbers written before
// the statistic with '*'; terms are joined with '+' or '-'.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rths/simulation/criteria.hpp"
#include "rths/stats/statistic.hpp"

namespace rths {

struct ObjectiveTerm {
  double weight = 1.0;
  Statistic statistic;  ///< of those with StatisticInfo::in_objectives
  int criterion = 0;    ///< 0 = J1 … 8 = J9
  /// "p95(J4)", "cvar95(J4)", "mean(J2)" (without the weight).
  std::string statistic_text() const;
};

class Objective {
 public:
  /// Parses; throws InputError with what was expected at which character.
  static Objective parse(std::string_view text);

  /// Σ weight · statistic over the runs' criteria, in the order given (the mean is summed in
  /// that order, so the same runs in the same order give the same bits).
  double evaluate(std::span<const Criteria> runs) const;

  const std::vector<ObjectiveTerm>& terms() const { return terms_; }
  /// The criteria the objective uses (0-based, ascending, each once).
  std::vector<int> criteria() const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::vector<ObjectiveTerm> terms_;
};

}  // namespace rths
