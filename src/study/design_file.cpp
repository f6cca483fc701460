#include "rths/study/design_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <fstream>
#include <sstream>

#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"

namespace rths {
namespace {

/// One cell of a line: its text without surrounding blanks and its 1-based column.
struct DesignCell {
  std::string_view text;
  std::size_t column = 1;
};

std::vector<DesignCell> split(std::string_view line) {
  std::vector<DesignCell> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    std::size_t a = start, b = end;
    while (a < b && (line[a] == ' ' || line[a] == '\t')) ++a;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r')) --b;
    cells.push_back({line.substr(a, b - a), a + 1});
    if (end == line.size()) break;
    start = end + 1;
  }
  return cells;
}

bool blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

}  // namespace

DesignFile DesignFile::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("design file '" + path.string() + "' cannot be read");
  const std::string name = path.string();
  const auto fail = [&](std::size_t line, std::size_t column, const std::string& what) {
    throw InputError(fmt::format("{}:{}:{}: {}", name, line, column, what));
  };
  DesignFile d;
  std::vector<const PlantParameterInfo*> info;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (blank(line)) continue;
    const auto cells = split(line);
    if (d.columns.empty()) {  // the header
      for (const auto& c : cells) {
        const PlantParameterInfo* p = find_plant_parameter(c.text);
        if (!p) {
          fail(number, c.column, fmt::format("unknown column '{}'; the header names plant parameters: {}", c.text,
                                             plant_parameter_names()));
        }
        if (std::find(info.begin(), info.end(), p) != info.end()) fail(number, c.column, fmt::format("column '{}' appears twice", c.text));
        info.push_back(p);
        d.columns.emplace_back(c.text);
      }
      continue;
    }
    if (cells.size() != d.columns.size()) {
      std::string names;
      for (const auto& c : d.columns) names += (names.empty() ? "" : ", ") + c;
      fail(number, cells.size() < d.columns.size() ? line.size() + 1 : cells[d.columns.size()].column,
           fmt::format("{} cells, expected {} ({})", cells.size(), d.columns.size(), names));
    }
    std::vector<double> row;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const DesignCell& c = cells[k];
      if (c.text.empty()) fail(number, c.column, fmt::format("missing value of {}", d.columns[k]));
      double v = 0.0;
      const auto [end, ec] = std::from_chars(c.text.data(), c.text.data() + c.text.size(), v);
      if (ec != std::errc() || end != c.text.data() + c.text.size() || !std::isfinite(v)) {
        fail(number, c.column, fmt::format("{}: '{}' is not a finite number", d.columns[k], c.text));
      }
      std::string why;
      if (!info[k]->IsValidValue(v, &why)) fail(number, c.column, why);
      row.push_back(v);
    }
    d.rows.push_back(std::move(row));
  }
  if (d.columns.empty()) throw InputError("design file '" + name + "' is empty: expected a header of plant parameter names");
  if (d.rows.empty()) throw InputError("design file '" + name + "' has a header but no rows (one row per sample)");
  return d;
}

}  // namespace rths
