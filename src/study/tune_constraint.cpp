#include "rths/study/tune_constraint.hpp"

#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "util/text_trim.hpp"

namespace rths {

std::string TuneConstraint::text() const {
  return fmt::format("{}({}) {} {}", statistic.name(), quantity.name(), at_least ? ">=" : "<=", bound);
}

double TuneConstraint::value(std::span<const RunRecord> runs) const {
  std::vector<double> values;
  for (const auto& r : runs) {
    if (quantity.kind == RunQuantity::Kind::kCriterion && r.status != RunStatus::kOk) continue;
    values.push_back(quantity.of(r));
  }
  return SampleValues(values).statistic(statistic);
}

double TuneConstraint::violation(double value) const {
  if (std::isnan(value)) return kUnmeasured;
  const double miss = at_least ? bound - value : value - bound;
  if (!(miss > 0.0)) return 0.0;
  return miss / (bound != 0.0 ? std::fabs(bound) : 1.0);
}

std::optional<TuneConstraint> parse_tune_constraint(std::string_view text, std::string* why) {
  const auto fail = [&](const std::string& what) -> std::optional<TuneConstraint> {
    if (why) {
      *why = what + "; a constraint is STATISTIC(QUANTITY) >= or <= a number, e.g. \"min(force_margin) >= 0.2\" or "
                    "\"max(J4) <= 40\", with a statistic " + objective_statistics_text() + " and a quantity " +
             run_quantity_names_text();
    }
    return std::nullopt;
  };
  const std::string_view t = trim_blanks(text);
  const std::size_t open = t.find('('), close = t.find(')');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open) {
    return fail("'" + std::string(t) + "' has no STATISTIC(QUANTITY)");
  }
  TuneConstraint c;
  std::string problem;
  const auto statistic = parse_statistic(trim_blanks(t.substr(0, open)), &problem);
  if (!statistic || !statistic_info(statistic->kind).in_objectives) {
    return fail("unknown statistic '" + std::string(trim_blanks(t.substr(0, open))) + "'" +
                (problem.empty() || problem == objective_statistics_text() ? "" : " (expected " + problem + ")"));
  }
  const auto quantity = parse_run_quantity(trim_blanks(t.substr(open + 1, close - open - 1)));
  if (!quantity) return fail("unknown quantity '" + std::string(trim_blanks(t.substr(open + 1, close - open - 1))) + "'");
  if (statistic->kind == StatisticKind::kCvar && !quantity->higher_is_worse()) {
    return fail("cvarNN is the mean of the highest values, the good end of a margin: bound min(" + quantity->name() +
                ") or a low percentile such as p5(" + quantity->name() + ") instead");
  }
  const std::string_view rest = trim_blanks(t.substr(close + 1));
  if (rest.size() < 2 || (rest.substr(0, 2) != ">=" && rest.substr(0, 2) != "<=")) {
    return fail("expected '>=' or '<=' after '" + std::string(t.substr(0, close + 1)) + "'");
  }
  const std::string_view number = trim_blanks(rest.substr(2));
  double bound = 0.0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), bound);
  if (number.empty() || ec != std::errc() || end != number.data() + number.size() || !std::isfinite(bound)) {
    return fail("'" + std::string(number) + "' is not a finite number");
  }
  c.statistic = *statistic;
  c.quantity = *quantity;
  c.at_least = rest[0] == '>';
  c.bound = bound;
  return c;
}

}  // namespace rths
