// The stability table of a set of plants (docs/model.md §13): per controller and case, how many
// plants' linearised loops are unstable, with the exact interval of that probability, and the
// margins' medians. `rths summary` shows it for a results file and for a stability file.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "rths/io/table.hpp"

namespace rths {

/// One controller and case: each plant's margins (NaN where the analysis failed).
struct StabilityGroup {
  std::string controller;
  std::string case_name;
  std::vector<double> stability_margin_per_s;  ///< 1/s
  std::vector<double> delay_margin_ms;         ///< ms; +inf where no delay destabilises
};

/// The median of the non-NaN values (±inf count as values; type 7 between the middle two), NaN
/// when there are none.
double median_of(std::span<const double> values);

/// Columns (the JSON keys): controller, case, plants (with a margin), unstable (stability_margin
/// ≤ 0), P unstable, CI95 low, CI95 high (Clopper–Pearson), median stability_margin (1/s),
/// median delay_margin_ms (ms). A median that is +inf is shown as "inf" in text and null in JSON.
Table stability_table(std::span<const StabilityGroup> groups, const std::string& title, const std::string& label,
                      bool partial);

}  // namespace rths
