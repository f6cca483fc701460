#include "rths/study/failure_event.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "util/text_trim.hpp"

namespace rths {
namespace {

double or_minus_one(double v) { return std::isnan(v) ? -1.0 : v; }

}  // namespace

double stability_grade(const RunRecord& run) {
  const double sigma = run.stability_margin_per_s;
  if (std::isnan(sigma)) return std::numeric_limits<double>::quiet_NaN();
  if (sigma <= 0.0) return sigma;
  return run.delay_margin_ms / kStabilityGradeDelay_ms;  // NaN when it was not computed
}

std::string FailureEvent::text() const {
  if (kind == Kind::kNotOk) return "not-ok";
  if (kind == Kind::kUnstable) return "unstable";
  return fmt::format("{} {} {}", quantity.name(), quantity.higher_is_worse() ? ">" : "<", value);
}

double not_ok_stability_term(double grade) {
  const double e = kNotOkStabilityFloor;
  return grade >= 0.0 ? e + grade : e / (1.0 - grade / e);
}

double FailureEvent::margin(const RunRecord& run) const {
  if (kind == Kind::kNotOk) {
    const double g = or_minus_one(run.force_margin);
    if (run.status != RunStatus::kOk) return std::min(g, 0.0);
    // An ok run: also how far its loop is from instability, by a term > 0 (the run did not fail)
    // that is continuous and increasing through the stability boundary.
    const double s = stability_grade(run);
    if (std::isnan(s)) return g;
    return std::min(g, not_ok_stability_term(s));
  }
  if (kind == Kind::kUnstable) return or_minus_one(stability_grade(run));
  if (quantity.higher_is_worse()) {
    if (!run.finished()) return std::min(or_minus_one(run.force_margin), -1.0);
    return or_minus_one(1.0 - quantity.of(run) / value);
  }
  return or_minus_one(quantity.of(run) - value);
}

std::optional<FailureEvent> parse_failure_event(std::string_view text, std::string* why) {
  const std::string_view t = trim_blanks(text);
  FailureEvent e;
  if (t == "not-ok") return e;
  if (t == "unstable") {
    e.kind = FailureEvent::Kind::kUnstable;
    return e;
  }
  const std::size_t op = t.find_first_of("<>");
  const auto fail = [&](const std::string& what) -> std::optional<FailureEvent> {
    if (why) *why = what;
    return std::nullopt;
  };
  const std::string expected = "expected \"not-ok\", \"unstable\", \"J4 > 20\" (a criterion above a positive value) or "
                               "\"force_margin < 0.1\" (a margin below a value), with one of " + run_quantity_names_text();
  if (op == std::string_view::npos) return fail(expected);
  const auto quantity = parse_run_quantity(trim_blanks(t.substr(0, op)));
  if (!quantity) return fail("unknown quantity '" + std::string(trim_blanks(t.substr(0, op))) + "'; " + expected);
  const std::string_view number = trim_blanks(t.substr(op + 1));
  double value = 0.0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (number.empty() || ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value)) {
    return fail("'" + std::string(number) + "' is not a finite number; " + expected);
  }
  const bool above = t[op] == '>';
  if (quantity->higher_is_worse() != above) {
    return fail(quantity->higher_is_worse() ? "a criterion fails above its threshold: write '" + quantity->name() + " > ...'"
                                            : "a margin fails below its threshold: write '" + quantity->name() + " < ...'");
  }
  if (above && !(value > 0.0)) return fail("the threshold of a criterion must be > 0 (its margin is 1 - J/threshold)");
  e.kind = FailureEvent::Kind::kThreshold;
  e.quantity = *quantity;
  e.value = value;
  return e;
}

bool needs_stability_margins(std::span<const FailureEvent> events) {
  return std::any_of(events.begin(), events.end(), [](const FailureEvent& e) {
    return e.kind == FailureEvent::Kind::kUnstable ||
           (e.kind == FailureEvent::Kind::kThreshold && (e.quantity.kind == RunQuantity::Kind::kStabilityMargin ||
                                                         e.quantity.kind == RunQuantity::Kind::kDelayMargin));
  });
}

bool needs_delay_tolerance(std::span<const FailureEvent> events) {
  return std::any_of(events.begin(), events.end(), [](const FailureEvent& e) {
    return e.kind == FailureEvent::Kind::kThreshold && e.quantity.kind == RunQuantity::Kind::kDelayTolerance;
  });
}

double limit_state_value(std::span<const FailureEvent> events, const RunRecord& run) {
  double g = std::numeric_limits<double>::infinity();
  for (const auto& e : events) g = std::min(g, e.margin(run));
  return g;
}

}  // namespace rths
