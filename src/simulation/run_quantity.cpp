#include "rths/simulation/run_quantity.hpp"

namespace rths {

std::string RunQuantity::name() const {
  switch (kind) {
    case Kind::kCriterion: return std::string(criteria_schema().at(static_cast<std::size_t>(criterion)).name);
    case Kind::kForceMargin: return "force_margin";
    case Kind::kCommandMargin: return "command_margin";
    case Kind::kStabilityMargin: return "stability_margin";
    case Kind::kDelayMargin: return "delay_margin_ms";
    case Kind::kDelayTolerance: return "delay_tolerance_ms";
  }
  return "";
}

std::string RunQuantity::unit() const {
  if (kind == Kind::kCriterion) return std::string(criteria_schema().at(static_cast<std::size_t>(criterion)).unit);
  if (kind == Kind::kStabilityMargin) return "1/s";
  if (kind == Kind::kDelayMargin || kind == Kind::kDelayTolerance) return "ms";
  return "1";
}

double RunQuantity::of(const RunRecord& run) const {
  switch (kind) {
    case Kind::kCriterion: return run.criteria[criterion];
    case Kind::kForceMargin: return run.force_margin;
    case Kind::kCommandMargin: return run.command_margin;
    case Kind::kStabilityMargin: return run.stability_margin_per_s;
    case Kind::kDelayMargin: return run.delay_margin_ms;
    case Kind::kDelayTolerance: return run.delay_tolerance_ms;
  }
  return 0.0;
}

std::optional<RunQuantity> parse_run_quantity(std::string_view name) {
  if (name == "force_margin") return RunQuantity{RunQuantity::Kind::kForceMargin, 0};
  if (name == "command_margin") return RunQuantity{RunQuantity::Kind::kCommandMargin, 0};
  if (name == "stability_margin") return RunQuantity{RunQuantity::Kind::kStabilityMargin, 0};
  if (name == "delay_margin_ms") return RunQuantity{RunQuantity::Kind::kDelayMargin, 0};
  if (name == "delay_tolerance_ms") return RunQuantity{RunQuantity::Kind::kDelayTolerance, 0};
  if (const auto j = parse_criterion(name)) return RunQuantity{RunQuantity::Kind::kCriterion, *j};
  return std::nullopt;
}

std::string run_quantity_names_text() {
  return criterion_range_text() + ", force_margin, command_margin, stability_margin, delay_margin_ms or delay_tolerance_ms";
}

}  // namespace rths
