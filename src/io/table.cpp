#include "rths/io/table.hpp"

#include <algorithm>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace rths {
namespace {

bool in_groups(const Table& t, std::size_t r) {
  return r > 0 && std::find(t.group_starts.begin(), t.group_starts.end(), r) != t.group_starts.end();
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string render_text(const Table& t, bool markdown) {
  std::vector<std::size_t> width(t.headers.size(), 0);
  for (std::size_t c = 0; c < t.headers.size(); ++c) width[c] = t.headers[c].size();
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out = markdown ? "|" : "";
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : "";
      const bool right = c < t.numeric.size() && t.numeric[c];
      const std::string padded = right ? fmt::format("{:>{}}", cell, width[c]) : fmt::format("{:<{}}", cell, width[c]);
      out += markdown ? " " + padded + " |" : (c ? "  " : "") + padded;
    }
    return out + "\n";
  };
  std::string out = markdown ? "### " + t.title + "\n\n" : t.title + "\n";
  out += line(t.headers);
  if (markdown) {
    out += "|";
    for (std::size_t c = 0; c < width.size(); ++c) {
      const bool right = c < t.numeric.size() && t.numeric[c];
      out += " " + std::string(width[c] - (right ? 1 : 0), '-') + (right ? ":" : "") + " |";
    }
    out += "\n";
  } else {
    std::size_t total = 0;
    for (auto w : width) total += w + 2;
    out += std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  }
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!markdown && in_groups(t, r)) out += "\n";
    out += line(t.rows[r]);
  }
  return out + "\n";
}

std::string render_latex(const Table& t) {
  std::string spec;
  for (std::size_t c = 0; c < t.headers.size(); ++c) spec += c < t.numeric.size() && t.numeric[c] ? "r" : "l";
  std::string out = "\\begin{table}[htbp]\n  \\centering\n  \\caption{" + latex_escape(t.title) + "}\n";
  if (!t.label.empty()) out += "  \\label{" + t.label + "}\n";
  out += "  \\begin{tabular}{" + spec + "}\n    \\toprule\n    ";
  for (std::size_t c = 0; c < t.headers.size(); ++c) out += (c ? " & " : "") + t.headers[c];
  out += " \\\\\n    \\midrule\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (in_groups(t, r)) out += "    \\midrule\n";
    out += "    ";
    for (std::size_t c = 0; c < t.rows[r].size(); ++c) out += (c ? " & " : "") + latex_escape(t.rows[r][c]);
    out += " \\\\\n";
  }
  out += "    \\bottomrule\n  \\end{tabular}\n\\end{table}\n\n";
  return out;
}

}  // namespace

std::optional<TableFormat> parse_table_format(std::string_view s) {
  if (s == "text") return TableFormat::kText;
  if (s == "md") return TableFormat::kMarkdown;
  if (s == "csv") return TableFormat::kCsv;
  if (s == "latex") return TableFormat::kLatex;
  if (s == "json") return TableFormat::kJson;
  return std::nullopt;
}

std::string latex_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_': case '%': case '&': case '#': case '$': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

std::string render(const std::vector<Table>& tables, TableFormat format) {
  std::string out;
  if (format == TableFormat::kJson) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const auto& t : tables) {
      nlohmann::ordered_json jt;
      jt["title"] = t.title;
      jt["columns"] = t.headers;
      auto rows = nlohmann::ordered_json::array();
      for (const auto& row : t.rows) {
        nlohmann::ordered_json jr;
        for (std::size_t c = 0; c < row.size() && c < t.headers.size(); ++c) {
          const bool num = c < t.numeric.size() && t.numeric[c];
          if (num) {
            try {
              std::size_t used = 0;
              const double v = std::stod(row[c], &used);
              jr[t.headers[c]] = used == row[c].size() ? nlohmann::ordered_json(v) : nlohmann::ordered_json(row[c]);
            } catch (const std::exception&) {
              jr[t.headers[c]] = nullptr;  // "nan", "-" …
            }
          } else {
            jr[t.headers[c]] = row[c];
          }
        }
        rows.push_back(jr);
      }
      jt["rows"] = rows;
      all.push_back(jt);
    }
    return all.dump(2) + "\n";
  }
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const Table& t = tables[i];
    switch (format) {
      case TableFormat::kText: out += render_text(t, false); break;
      case TableFormat::kMarkdown: out += render_text(t, true); break;
      case TableFormat::kLatex: out += render_latex(t); break;
      case TableFormat::kCsv: {
        if (tables.size() > 1) out += "# " + t.title + "\n";
        for (std::size_t c = 0; c < t.headers.size(); ++c) out += (c ? "," : "") + csv_cell(t.headers[c]);
        out += "\n";
        for (const auto& row : t.rows) {
          for (std::size_t c = 0; c < row.size(); ++c) out += (c ? "," : "") + csv_cell(row[c]);
          out += "\n";
        }
        if (i + 1 < tables.size()) out += "\n";
        break;
      }
      case TableFormat::kJson: break;
    }
  }
  return out;
}

}  // namespace rths
