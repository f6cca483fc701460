// The stability table of a set of plants (docs/model.md §13): per controller and case, how many
// plants' linearised loops are unstable, with the exact interval of that probability, and the
// margins' medians. `rths summary` shows it for a results file and for a stability file.
#pragma once

#include <cstdint>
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
  std::vector<std::uint8_t> margin_basis;      ///< per plant (margin_basis flags); may be empty
  /// Per plant, the added delay its run tolerates by simulation (RunRecord::delay_tolerance_ms);
  /// empty or NaN where not computed.
  std::vector<double> delay_tolerance_ms;
};

/// The median of the non-NaN values (±inf count as values; type 7 between the middle two), NaN
/// when there are none.
double median_of(std::span<const double> values);

/// Columns (the JSON keys): controller, case, plants (all of them), analysis failed (plants
/// without margins: counted here, neither stable nor unstable), unstable (stability_margin ≤ 0),
/// P unstable (unstable / the plants analysed), CI95 low, CI95 high (Clopper–Pearson), median
/// stability_margin (1/s), median delay_margin_ms (ms), margin basis (margin_basis_text of the
/// plants', "a / b" when they differ); when some group has tolerances, median delay_tolerance_ms
/// and p5 delay_tolerance_ms (ms, over the runs; a run not ok without delay counts at −1 tick).
/// A median that is +inf is shown as "inf" in text and null in JSON.
Table stability_table(std::span<const StabilityGroup> groups, const std::string& title, const std::string& label,
                      bool partial);

}  // namespace rths
