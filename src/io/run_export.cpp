#include "rths/io/run_export.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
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

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }
/// A margin that may be infinite (delay_margin_ms: no delay destabilises): "inf" or "-inf" as
/// text, NaN as null.
nlohmann::ordered_json margin_value(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return number_or_null(v);
}

std::string csv_rows(const std::vector<ExportColumn>& columns) {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c].name;
  out += "\n";
  const std::size_t runs = columns.empty() ? 0 : std::max(columns[0].labels.size(), columns[0].numbers.size());
  for (std::size_t i = 0; i < runs; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) out += ',';
      const ExportColumn& col = columns[c];
      if (col.kind == ExportColumn::Kind::kLabel) {
        out += col.labels[i];
      } else if (col.kind == ExportColumn::Kind::kCount) {
        out += fmt::format("{}", static_cast<std::uint64_t>(col.numbers[i]));
      } else {
        out += fmt::format("{}", col.numbers[i]);
      }
    }
    out += '\n';
  }
  return out;
}

std::string json_rows(const std::vector<ExportColumn>& columns) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const std::size_t runs = columns.empty() ? 0 : std::max(columns[0].labels.size(), columns[0].numbers.size());
  for (std::size_t i = 0; i < runs; ++i) {
    nlohmann::ordered_json row;
    for (const ExportColumn& col : columns) {
      switch (col.kind) {
        case ExportColumn::Kind::kLabel: row[col.name] = col.labels[i]; break;
        case ExportColumn::Kind::kCount: row[col.name] = static_cast<std::uint64_t>(col.numbers[i]); break;
        case ExportColumn::Kind::kNumber: row[col.name] = number_or_null(col.numbers[i]); break;
        case ExportColumn::Kind::kMargin: row[col.name] = margin_value(col.numbers[i]); break;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows.dump(1) + "\n";
}

}  // namespace

const std::vector<std::pair<std::string, ExportColumn::Kind>>& export_trailing_columns() {
  using Kind = ExportColumn::Kind;
  static const std::vector<std::pair<std::string, Kind>> columns = {
      {"status", Kind::kLabel},           {"force_margin", Kind::kNumber},     {"peak_command", Kind::kNumber},
      {"command_margin", Kind::kNumber},  {"stability_margin", Kind::kMargin}, {"delay_margin_ms", Kind::kMargin},
      {"margin_basis", Kind::kLabel},     {"delay_tolerance_ms", Kind::kNumber}, {"delay_tolerance_capped", Kind::kCount}};
  return columns;
}

std::vector<ExportColumn> export_columns(const ResultsFile& r) {
  using Kind = ExportColumn::Kind;
  std::vector<ExportColumn> columns;
  const auto add = [&](std::string name, Kind kind) { columns.push_back(ExportColumn{std::move(name), kind, {}, {}}); };
  add("sample", Kind::kCount);
  add("controller", Kind::kLabel);
  add("case", Kind::kLabel);
  add("motion", Kind::kLabel);
  for (const auto& p : r.parameter_names) add(p, Kind::kNumber);
  for (int j = 1; j <= kNumCriteria; ++j) add(fmt::format("J{}", j), Kind::kNumber);
  for (const auto& [name, kind] : export_trailing_columns()) add(name, kind);
  const std::size_t np = r.parameter_names.size();
  for_each_run(r, [&](std::uint64_t i, std::size_t ci, std::size_t k, std::size_t m) {
    const auto& comb = r.combinations[r.combination_index(ci, k, m)];
    std::size_t c = 0;
    columns[c++].numbers.push_back(static_cast<double>(i));
    columns[c++].labels.push_back(r.controllers[ci]);
    columns[c++].labels.push_back(r.cases[k]);
    columns[c++].labels.push_back(r.motions[m]);
    for (std::size_t p = 0; p < np; ++p) columns[c++].numbers.push_back(r.sample_values[i * np + p]);
    for (int j = 0; j < kNumCriteria; ++j) {
      columns[c++].numbers.push_back(comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)]);
    }
    columns[c++].labels.push_back(status_name(comb.status[i]));
    for (const auto* v : {&comb.force_margin, &comb.peak_command_m, &comb.command_margin, &comb.stability_margin_per_s,
                          &comb.delay_margin_ms}) {
      columns[c++].numbers.push_back((*v)[i]);
    }
    columns[c++].labels.push_back(margin_basis_text(static_cast<std::uint8_t>(comb.margin_basis[i])));
    columns[c++].numbers.push_back(comb.delay_tolerance_ms[i]);
    columns[c++].numbers.push_back(comb.delay_tolerance_capped[i]);
  });
  return columns;
}

std::string export_runs(const ResultsFile& results, OutputFormat format) {
  switch (format) {
    case OutputFormat::kCsv: return csv_rows(export_columns(results));
    case OutputFormat::kJson: return json_rows(export_columns(results));
    default: break;
  }
  throw InputError("rths export writes csv or json, not " + std::string(to_string(format)));
}

std::string export_csv(const ResultsFile& results) { return export_runs(results, OutputFormat::kCsv); }

}  // namespace rths
