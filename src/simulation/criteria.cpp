#include "rths/simulation/criteria.hpp"

#include "simulation/criteria_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rths {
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
