#include "rths/io/run_export.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "rths/error.hpp"
#include "rths/simulation/criteria.hpp"

namespace rths {
namespace {

std::string status_name(std::int8_t s) {
  if (s == kPendingStatus) return "pending";
  return std::string(to_string(static_cast<RunStatus>(s)));
}

/// Calls row(sample, controller, case, motion) for every run, in export order.
template <class Row>
void for_each_run(const ResultsFile& r, Row&& row) {
  for (std::uint64_t i = 0; i < r.num_samples; ++i) {
    for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
      for (std::size_t k = 0; k < r.cases.size(); ++k) {
        for (std::size_t m = 0; m < r.motions.size(); ++m) row(i, ci, k, m);
      }
    }
  }
}

std::string csv_rows(const ResultsFile& r) {
  std::string out = "sample,controller,case,motion";
  for (const auto& p : r.parameter_names) out += "," + p;
  for (int j = 1; j <= kNumCriteria; ++j) out += fmt::format(",J{}", j);
  out += ",status,force_margin,peak_command,command_margin,stability_margin,delay_margin_ms\n";
  const std::size_t np = r.parameter_names.size();
  for_each_run(r, [&](std::uint64_t i, std::size_t ci, std::size_t k, std::size_t m) {
    const auto& comb = r.combinations[r.combination_index(ci, k, m)];
    out += fmt::format("{},{},{},{}", i, r.controllers[ci], r.cases[k], r.motions[m]);
    for (std::size_t p = 0; p < np; ++p) out += fmt::format(",{}", r.sample_values[i * np + p]);
    for (int j = 0; j < kNumCriteria; ++j) out += fmt::format(",{}", comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)]);
    out += fmt::format(",{},{},{},{},{},{}\n", status_name(comb.status[i]), comb.force_margin[i], comb.peak_command_m[i],
                       comb.command_margin[i], comb.stability_margin_per_s[i], comb.delay_margin_ms[i]);
  });
  return out;
}

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }
/// A margin that may be infinite (delay_margin_ms: no delay destabilises): "inf" or "-inf" as
/// text, NaN as null.
nlohmann::ordered_json margin_value(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return number_or_null(v);
}

std::string json_rows(const ResultsFile& r) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const std::size_t np = r.parameter_names.size();
  for_each_run(r, [&](std::uint64_t i, std::size_t ci, std::size_t k, std::size_t m) {
    const auto& comb = r.combinations[r.combination_index(ci, k, m)];
    nlohmann::ordered_json row;
    row["sample"] = i;
    row["controller"] = r.controllers[ci];
    row["case"] = r.cases[k];
    row["motion"] = r.motions[m];
    for (std::size_t p = 0; p < np; ++p) row[r.parameter_names[p]] = number_or_null(r.sample_values[i * np + p]);
    for (int j = 0; j < kNumCriteria; ++j) {
      row[fmt::format("J{}", j + 1)] = number_or_null(comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)]);
    }
    row["status"] = status_name(comb.status[i]);
    row["force_margin"] = number_or_null(comb.force_margin[i]);
    row["peak_command"] = number_or_null(comb.peak_command_m[i]);
    row["command_margin"] = number_or_null(comb.command_margin[i]);
    row["stability_margin"] = margin_value(comb.stability_margin_per_s[i]);
    row["delay_margin_ms"] = margin_value(comb.delay_margin_ms[i]);
    rows.push_back(std::move(row));
  });
  return rows.dump(1) + "\n";
}

}  // namespace

std::string export_runs(const ResultsFile& results, OutputFormat format) {
  switch (format) {
    case OutputFormat::kCsv: return csv_rows(results);
    case OutputFormat::kJson: return json_rows(results);
    default: break;
  }
  throw InputError("rths export writes csv or json, not " + std::string(to_string(format)));
}

std::string export_csv(const ResultsFile& results) { return export_runs(results, OutputFormat::kCsv); }

}  // namespace rths
