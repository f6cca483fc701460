#include "rths/simulation/criteria.hpp"

#include "simulation/criteria_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rths {

const std::array<CriterionInfo, kNumCriteria>& criteria_schema() {
  static const std::array<CriterionInfo, kNumCriteria> schema = {{
      {"J1", "ms", 1, "x_meas vs x_t", "time delay of the tracking (lag of the best correlation)", 0},
      {"J2", "%", 1, "x_meas vs x_t", "tracking error, normalised RMS", 0},
      {"J3", "%", 1, "x_meas vs x_t", "tracking error, peak", 0},
      {"J4", "%", 1, "x_meas vs x_r1", "floor-1 error against the reference structure, normalised RMS", 0},
      {"J5", "%", 1, "x_meas vs x_r1", "floor-1 error against the reference structure, peak", 0},
      {"J6", "%", 2, "x2 vs x_r2", "floor-2 error, normalised RMS", 1},
      {"J7", "%", 3, "x3 vs x_r3", "floor-3 error, normalised RMS", 1},
      {"J8", "%", 2, "x2 vs x_r2", "floor-2 error, peak", 1},
      {"J9", "%", 3, "x3 vs x_r3", "floor-3 error, peak", 1},
  }};
  return schema;
}

std::optional<int> parse_criterion(std::string_view name) {
  if (name.size() < 2 || (name[0] != 'J' && name[0] != 'j')) return std::nullopt;
  for (std::size_t i = 0; i < criteria_schema().size(); ++i) {
    if (name.substr(1) == criteria_schema()[i].name.substr(1)) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::string criterion_range_text() {
  return std::string(criteria_schema().front().name) + " ... " + std::string(criteria_schema().back().name);
}

std::string criteria_span_text() {
  return std::string(criteria_schema().front().name) + "-" + std::string(criteria_schema().back().name);
}

std::string criteria_units_text() {
  std::string out;
  const auto& c = criteria_schema();
  for (std::size_t first = 0; first < c.size();) {
    std::size_t last = first;
    while (last + 1 < c.size() && c[last + 1].unit == c[first].unit) ++last;
    out += (out.empty() ? "" : ", ") + std::string(c[first].name) + (last > first ? "-" + std::string(c[last].name) : "") +
           " " + std::string(c[first].unit);
    first = last + 1;
  }
  return out;
}

std::string criterion_label(int index) {
  const auto& c = criteria_schema().at(static_cast<std::size_t>(index));
  return std::string(c.name) + " (" + std::string(c.unit) + ")";
}

std::string criterion_latex(int index) {
  const auto& c = criteria_schema().at(static_cast<std::size_t>(index));
  const std::string unit = c.unit == "%" ? "\\%" : std::string(c.unit);
  return "$J_{" + std::string(c.name.substr(1)) + "}$ (" + unit + ")";
}
namespace {

void require_same_length(std::span<const double> a, std::span<const double> b, const char* what) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(std::string("criteria: ") + what + ": lengths " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                " differ");
  }
  if (a.size() < 2) throw std::invalid_argument(std::string("criteria: ") + what + ": fewer than 2 samples");
}

}  // namespace

// One run's criteria are the one-lane instances of criteria_lanes.hpp.

int best_correlation_lag(std::span<const double> target, std::span<const double> tracking, int max_lag) {
  require_same_length(target, tracking, "J1");
  const std::size_t n = target.size();
  if (max_lag < 0 || static_cast<std::size_t>(max_lag) + 2 > n) {
    throw std::invalid_argument("criteria: J1: " + std::to_string(n) +
                                " samples are too few for lags up to " + std::to_string(max_lag));
  }
  return static_cast<int>(criteria::best_correlation_lag(target.data(), tracking.data(), n, max_lag));
}

double nrms_error_percent(std::span<const double> a, std::span<const double> b) {
  require_same_length(a, b, "NRMS");
  return criteria::nrms_error_percent(a.data(), b.data(), a.size());
}

double peak_error_percent(std::span<const double> a, std::span<const double> b) {
  require_same_length(a, b, "peak");
  return criteria::peak_error_percent(a.data(), b.data(), a.size());
}

Criteria compute_criteria(const CriteriaSignals& s, double dt_s) {
  const std::size_t n = s.target_m.size();
  for (const auto& other : {s.tracking_m, s.numerical2_m, s.numerical3_m, s.reference1_m, s.reference2_m, s.reference3_m}) {
    require_same_length(s.target_m, other, "signals");
  }
  criteria::require_enough_samples(n);
  return criteria::compute(s.target_m.data(), s.tracking_m.data(), s.numerical2_m.data(), s.numerical3_m.data(),
                           s.reference1_m.data(), s.reference2_m.data(), s.reference3_m.data(), n, dt_s)[0];
}

}  // namespace rths
