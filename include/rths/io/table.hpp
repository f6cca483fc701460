// A small table model and its renderings (aligned text, Markdown, CSV, LaTeX booktabs, JSON),
// shared by `rths summary` and the reports.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rths {

enum class TableFormat { kText, kMarkdown, kCsv, kLatex, kJson };
std::optional<TableFormat> parse_table_format(std::string_view s);  // text md csv latex json

struct Table {
  std::string title;                     ///< caption / heading
  std::string label;                     ///< LaTeX \label (optional)
  std::vector<std::string> headers;
  std::vector<std::vector<std::string>> rows;
  /// Cells that are numbers (right-aligned; unquoted in JSON). Same shape as a row.
  std::vector<bool> numeric;
  /// Row indices before which LaTeX draws \midrule and text a blank line (groups).
  std::vector<std::size_t> group_starts;
};

/// Renders tables one after another in the format. JSON: an array of {title, columns, rows}.
std::string render(const std::vector<Table>& tables, TableFormat format);

/// Escapes LaTeX specials (_ % & # $ { } ~ ^ \).
std::string latex_escape(std::string_view s);

}  // namespace rths
