// The transfer system's physical parameters that a study may make uncertain, each declared once:
// name, symbol, unit, nominal value, the benchmark's distribution, what it is and where it enters
// the model (docs/model.md §2). The study reader, the sampler, `rths simulate`'s per-parameter
// flags, the history writer, the results file, `rths export`, `rths parameters` and the
// generated table in docs/study-format.md all read this list. Adding an uncertain parameter is
// one entry here plus its use in the model (a field of PlantParameters).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rths/plant/plant_parameters.hpp"

namespace rths {

struct PlantParameterInfo {
  std::string name;         ///< study key ([parameters.NAME]), `rths simulate --NAME`, results column
  std::string symbol;       ///< as printed: "a3", "β1"
  std::string latex;        ///< for figures and LaTeX: "$a_3$"
  std::string unit;         ///< SI unit as text: "1/s", "1/s^2", "N/m"
  double nominal = 0.0;     ///< the benchmark's nominal value, in `unit`
  /// > 0: the benchmark samples it as N(nominal, benchmark_std²) (the four of every study);
  /// 0: fixed at `nominal` unless a study gives it a distribution.
  double benchmark_std = 0.0;
  bool positive = false;    ///< values must be > 0 (masses, stiffnesses); else any finite value
  std::string description;  ///< one line: what it is
  std::string enters;       ///< where it enters the model
  std::string history_attribute;  ///< root attribute of a time-history file ("a3_per_s")
  double PlantParameters::*field = nullptr;  ///< where PlantParameters holds it
  bool non_negative = false;  ///< values must be >= 0 (a delay); else as `positive` says

  /// Sampled by the benchmark (and so in every study and results file).
  bool in_benchmark() const { return benchmark_std > 0.0; }
  /// The value in `plant`.
  double value_in(const PlantParameters& plant) const { return plant.*field; }
  void set_in(PlantParameters& plant, double value) const { plant.*field = value; }
  /// False, with `why` naming the parameter, the value and what was expected, for a value outside
  /// its physical range (non-finite; ≤ 0 where it must be positive).
  bool IsValidValue(double value, std::string* why) const;
};

/// Every declared parameter: first the benchmark's four (a3, beta1, beta2, ke), then the optional
/// ones (me, zeta_e, a2, a1beta0).
const std::vector<PlantParameterInfo>& plant_parameter_schema();
/// The parameter called `name`, or nullptr.
const PlantParameterInfo* find_plant_parameter(std::string_view name);
/// "a3, beta1, beta2, ke, me, zeta_e, a2, a1beta0", for messages.
std::string plant_parameter_names();

/// The declarations as a Markdown table (docs/study-format.md holds it; `rths parameters
/// --format markdown`), as plain text, and as JSON (an array of objects, full precision).
std::string plant_parameters_markdown();
std::string plant_parameters_text();
std::string plant_parameters_json();

}  // namespace rths
