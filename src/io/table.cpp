#include "rths/io/table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace rths {
namespace {

bool in_groups(const Table& t, std::size_t r) {
  return std::find(t.group_starts.begin(), t.group_starts.end(), r) != t.group_starts.end();
}

/// The heading of the group starting at row r, or "" (no titles, or no group there).
std::string group_title(const Table& t, std::size_t r) {
  for (std::size_t g = 0; g < t.group_starts.size() && g < t.group_titles.size(); ++g) {
    if (t.group_starts[g] == r) return t.group_titles[g];
  }
  return "";
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// Full precision: the shortest text that reads back to the same double ("nan", "inf" as such).
std::string exact(double v) { return fmt::format("{}", v); }

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.{}f}", v, std::clamp(digits, 0, 17));
}

std::string latex_number(double v, int digits, bool scientific) {
  if (std::isnan(v)) return "--";
  if (std::isinf(v)) return v > 0 ? "$\\infty$" : "$-\\infty$";
  std::string s = scientific ? fmt::format("{:.2e}", v) : fixed(v, digits);
  if (scientific) {  // 1.23e-05 → $1.23 \cdot 10^{-5}$
    const auto e = s.find('e');
    const int exponent = std::stoi(s.substr(e + 1));
    return "$" + s.substr(0, e) + (exponent == 0 ? "" : fmt::format("\\cdot 10^{{{}}}", exponent)) + "$";
  }
  if (s.front() == '-') return "$-$" + s.substr(1);
  return s;
}

std::string note(const std::string& mark) { return mark.empty() ? "" : "\\textsuperscript{" + mark + "}"; }

std::string cell_csv(const Cell& c) {
  switch (c.kind) {
    case Cell::Kind::kText:
    case Cell::Kind::kLatex: return csv_cell(c.text);
    case Cell::Kind::kNumber: return exact(c.value);
    case Cell::Kind::kCount: return std::to_string(c.count);
    case Cell::Kind::kPlusMinus: return exact(c.value) + " +- " + exact(c.spread);
  }
  return "";
}

nlohmann::ordered_json cell_json(const Cell& c) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  switch (c.kind) {
    case Cell::Kind::kText:
    case Cell::Kind::kLatex: return c.text;
    case Cell::Kind::kNumber: return number(c.value);
    case Cell::Kind::kCount: return c.count;
    case Cell::Kind::kPlusMinus: {
      nlohmann::ordered_json j;
      j["mean"] = number(c.value);
      j["std"] = number(c.spread);
      return j;
    }
  }
  return nullptr;
}

bool numeric_column(const Table& t, std::size_t c) {
  for (const auto& row : t.rows) {
    if (c < row.size()) return row[c].is_numeric();
  }
  return false;
}

std::string render_text(const Table& t, bool markdown) {
  const TableFormat f = markdown ? TableFormat::kMarkdown : TableFormat::kText;
  std::vector<std::vector<std::string>> shown;
  for (const auto& row : t.rows) {
    std::vector<std::string> cells;
    for (const auto& c : row) cells.push_back(c.display(f));
    shown.push_back(std::move(cells));
  }
  std::vector<std::size_t> width(t.headers.size(), 0);
  for (std::size_t c = 0; c < t.headers.size(); ++c) width[c] = t.headers[c].size();
  for (const auto& row : shown) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::vector<bool> right(width.size());
  for (std::size_t c = 0; c < width.size(); ++c) right[c] = numeric_column(t, c);
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out = markdown ? "|" : "";
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : "";
      const std::string padded = right[c] ? fmt::format("{:>{}}", cell, width[c]) : fmt::format("{:<{}}", cell, width[c]);
      out += markdown ? " " + padded + " |" : (c ? "  " : "") + padded;
    }
    return out + "\n";
  };
  std::string out = markdown ? "### " + t.title + "\n\n" : t.title + "\n";
  out += line(t.headers);
  if (markdown) {
    out += "|";
    for (std::size_t c = 0; c < width.size(); ++c) {
      out += " " + std::string(width[c] - (right[c] ? 1 : 0), '-') + (right[c] ? ":" : "") + " |";
    }
    out += "\n";
  } else {
    std::size_t total = 0;
    for (auto w : width) total += w + 2;
    out += std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  }
  for (std::size_t r = 0; r < shown.size(); ++r) {
    const std::string heading = group_title(t, r);
    if (!markdown && r > 0 && in_groups(t, r)) out += "\n";
    if (!heading.empty()) {
      if (markdown) {
        std::vector<std::string> cells(width.size());
        cells[0] = "**" + heading + "**";
        out += line(cells);
      } else {
        out += heading + "\n";
      }
    }
    out += line(shown[r]);
  }
  return out + "\n";
}

/// The table as LaTeX lays it out: leading columns turned into group headings, hidden ones out.
Table latex_layout(const Table& in) {
  if (in.latex_group_columns == 0 && in.latex_hidden_columns.empty() && in.latex_intervals.empty()) return in;
  auto interval_at = [&](std::size_t c) -> const Table::Interval* {
    for (const auto& i : in.latex_intervals) {
      if (i.low_column == c) return &i;
    }
    return nullptr;
  };
  const auto plus_minus_at = [&](std::size_t c) {
    return std::find(in.latex_plus_minus.begin(), in.latex_plus_minus.end(), c) != in.latex_plus_minus.end();
  };
  auto kept = [&](std::size_t c) {
    for (const auto& i : in.latex_intervals) {
      if (c == i.low_column + 1) return false;  // the high bound, shown with the low one
    }
    if ((c >= 1 && plus_minus_at(c - 1)) || (c >= 2 && plus_minus_at(c - 2))) return false;  // shown as ± half
    return c >= in.latex_group_columns &&
           std::find(in.latex_hidden_columns.begin(), in.latex_hidden_columns.end(), c) == in.latex_hidden_columns.end();
  };
  Table t;
  t.title = in.latex_title.empty() ? in.title : in.latex_title;
  t.label = in.label;
  for (std::size_t c = 0; c < in.headers.size(); ++c) {
    if (!kept(c)) continue;
    t.headers.push_back(in.headers[c]);
    const Table::Interval* interval = interval_at(c);
    if (interval) {
      t.latex_headers.push_back(interval->latex_header);
    } else {
      t.latex_headers.push_back(c < in.latex_headers.size() ? in.latex_headers[c] : latex_escape(in.headers[c]));
    }
  }
  std::string previous;
  for (std::size_t r = 0; r < in.rows.size(); ++r) {
    std::string key;
    for (std::size_t c = 0; c < in.latex_group_columns && c < in.rows[r].size(); ++c) {
      // A bare number names itself by its column: "case 1", not "1".
      const std::string value = in.rows[r][c].display(TableFormat::kText);
      const bool bare = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
      key += (c ? ", " : "") + (bare && c < in.headers.size() ? in.headers[c] + " " + value : value);
    }
    if (in.latex_group_columns > 0 && (r == 0 || key != previous)) {
      t.group_starts.push_back(t.rows.size());
      t.group_titles.push_back(key);
    } else if (in.latex_group_columns == 0 && in_groups(in, r)) {
      t.group_starts.push_back(t.rows.size());
      t.group_titles.push_back(group_title(in, r));
    }
    previous = key;
    std::vector<Cell> row;
    for (std::size_t c = 0; c < in.rows[r].size(); ++c) {
      if (!kept(c)) continue;
      if (plus_minus_at(c) && c + 2 < in.rows[r].size()) {
        const Cell& value = in.rows[r][c];
        const double half = 0.5 * (in.rows[r][c + 2].value - in.rows[r][c + 1].value);
        row.push_back(Cell::plus_minus(value.value, half, value.digits));
      } else if (interval_at(c) && c + 1 < in.rows[r].size()) {
        const Cell& low = in.rows[r][c];
        const Cell& high = in.rows[r][c + 1];
        row.push_back(Cell("[" + low.display(TableFormat::kLatex) + ", " + high.display(TableFormat::kLatex) + "]"));
        row.back().kind = Cell::Kind::kLatex;
      } else {
        row.push_back(in.rows[r][c]);
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string render_latex(const Table& table) {
  const Table t = latex_layout(table);
  const std::size_t ncols = t.headers.size();
  std::string spec;
  for (std::size_t c = 0; c < ncols; ++c) spec += numeric_column(t, c) ? "r" : "l";
  if (ncols == 1 && !numeric_column(t, 0)) spec = "p{0.95\\linewidth}";  // one column of sentences: wrapped
  std::string header_row;
  for (std::size_t c = 0; c < ncols; ++c) {
    header_row += (c ? " & " : "") + (c < t.latex_headers.size() ? t.latex_headers[c] : latex_escape(t.headers[c]));
  }
  header_row += " \\\\\n";
  std::string body;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (r > 0 && in_groups(t, r)) body += "    \\midrule\n";
    const std::string heading = group_title(t, r);
    if (!heading.empty()) body += fmt::format("    \\multicolumn{{{}}}{{l}}{{\\textit{{{}}}}} \\\\\n", ncols, latex_escape(heading));
    body += "    ";
    for (std::size_t c = 0; c < t.rows[r].size(); ++c) body += (c ? " & " : "") + t.rows[r][c].display(TableFormat::kLatex);
    body += " \\\\\n";
  }
  const std::string size = ncols > 6 ? "\\footnotesize" : "\\small";
  const std::string sep = ncols > 9 ? "3pt" : "4pt";
  const std::string caption = latex_escape(t.title);
  std::string key = t.label;  // \label keys: letters, digits and : - . only
  for (auto& c : key) c = std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '.' ? c : '-';
  const std::string label = key.empty() ? "" : "\\label{" + key + "}";
  if (t.rows.size() + t.group_titles.size() > kLatexFloatRows) {
    return "{" + size + "\\setlength{\\tabcolsep}{" + sep + "}\n\\begin{longtable}{" + spec + "}\n  \\caption{" + caption + "}" +
           label + " \\\\\n    \\toprule\n    " + header_row + "    \\midrule\n  \\endfirsthead\n  \\caption[]{" + caption +
           " (continued)} \\\\\n    \\toprule\n    " + header_row + "    \\midrule\n  \\endhead\n    \\bottomrule\n  \\endfoot\n" +
           body + "\\end{longtable}}\n\n";
  }
  return "\\begin{table}[htbp]\n  \\centering\n  " + size + "\n  \\setlength{\\tabcolsep}{" + sep + "}\n  \\caption{" + caption + "}" +
         label + "\n  \\begin{tabular}{" + spec + "}\n    \\toprule\n    " + header_row + "    \\midrule\n" + body +
         "    \\bottomrule\n  \\end{tabular}\n\\end{table}\n\n";
}

/// Lines a table takes in LaTeX: its rows and its group headings.
std::size_t latex_rows(const Table& t) {
  const Table l = latex_layout(t);
  return l.rows.size() + l.group_titles.size();
}

}  // namespace

Cell Cell::number(double v, int digits) {
  Cell c;
  c.kind = Kind::kNumber;
  c.value = v;
  c.digits = digits;
  return c;
}

Cell Cell::p_value(double p) {
  Cell c = number(p, 2);
  c.scientific = true;
  return c;
}

Cell Cell::probability(double p) {
  if (p == 0.0) return number(0.0, 0);
  Cell c = number(p, 2);
  c.scientific = true;
  return c;
}

Cell Cell::integer(std::int64_t n) {
  Cell c;
  c.kind = Kind::kCount;
  c.count = n;
  return c;
}

Cell Cell::plus_minus(double mean, double spread, int digits) {
  Cell c = number(mean, digits);
  c.kind = Kind::kPlusMinus;
  c.spread = spread;
  return c;
}

std::string Cell::display(TableFormat format) const {
  const bool latex = format == TableFormat::kLatex;
  switch (kind) {
    case Kind::kText: return latex ? latex_escape(text) + note(latex_note) : text;
    case Kind::kLatex: return text;
    case Kind::kCount: return std::to_string(count);
    case Kind::kNumber:
      if (format == TableFormat::kCsv) return exact(value);
      if (scientific && value >= 0.0 && value < kPValueFloor) {
        return (latex ? std::string("$<10^{-16}$") + note(latex_note) : std::string("< 1e-16"));
      }
      if (latex) return latex_number(value, digits, scientific) + note(latex_note);
      return scientific && std::isfinite(value) ? fmt::format("{:.2e}", value) : fixed(value, digits);
    case Kind::kPlusMinus:
      if (latex) {
        if (!std::isfinite(value)) return "--";
        return "$" + fixed(value, digits) + " \\pm " + fixed(spread, digits) + "$";
      }
      return fixed(value, digits) + " ± " + fixed(spread, digits);
  }
  return "";
}

int decimals_for_uncertainty(double u, int fallback) {
  if (!std::isfinite(u) || u <= 0.0) return fallback;
  return std::clamp(-static_cast<int>(std::floor(std::log10(u))), 0, 6);
}


std::string latex_escape(std::string_view s) {
  static const std::pair<std::string_view, std::string_view> symbols[] = {
      {"±", "$\\pm$"}, {"×", "$\\times$"}, {"·", "$\\cdot$"}, {"≤", "$\\leq$"}, {"≥", "$\\geq$"},
      {"−", "$-$"}, {"²", "$^2$"}, {"μ", "$\\mu$"}};
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    bool replaced = false;
    for (const auto& [utf8, latex] : symbols) {
      if (s.substr(i, utf8.size()) == utf8) {
        out += latex;
        i += utf8.size() - 1;
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    const char c = s[i];
    switch (c) {
      case '_': case '%': case '&': case '#': case '$': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      case '<': out += "\\textless{}"; break;  // OT1 text fonts draw < > | as other glyphs
      case '>': out += "\\textgreater{}"; break;
      case '|': out += "\\textbar{}"; break;
      default: out += c;
    }
  }
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

/// One table as an HTML <table>: the title as caption, numbers right-aligned (class "num"),
/// rounded as the text tables round them; every text escaped.
std::string render_html(const Table& t) {
  std::string out = "<table>\n<caption>" + html_escape(t.title) + "</caption>\n<thead><tr>";
  for (std::size_t c = 0; c < t.headers.size(); ++c) {
    out += std::string(numeric_column(t, c) ? "<th class=\"num\">" : "<th>") + html_escape(t.headers[c]) + "</th>";
  }
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      out += std::string(row[c].is_numeric() ? "<td class=\"num\">" : "<td>") + html_escape(row[c].display(TableFormat::kText)) +
             "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace

std::string render(const std::vector<Table>& tables, TableFormat format) {
  std::string out;
  if (format == TableFormat::kHtml) {
    for (const auto& t : tables) out += render_html(t);
    return out;
  }
  if (format == TableFormat::kJson) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const auto& t : tables) {
      nlohmann::ordered_json jt;
      jt["title"] = t.title;
      if (t.partial) jt["partial"] = true;
      jt["columns"] = t.headers;
      auto rows = nlohmann::ordered_json::array();
      for (const auto& row : t.rows) {
        nlohmann::ordered_json jr;
        for (std::size_t c = 0; c < row.size() && c < t.headers.size(); ++c) jr[t.headers[c]] = cell_json(row[c]);
        rows.push_back(jr);
      }
      jt["rows"] = rows;
      all.push_back(jt);
    }
    return all.dump(2) + "\n";
  }
  if (format == TableFormat::kLatex) {
    bool long_table = false;
    for (const auto& t : tables) long_table = long_table || latex_rows(t) > kLatexFloatRows;
    out += long_table ? "% requires: booktabs, longtable\n" : "% requires: booktabs\n";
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
          for (std::size_t c = 0; c < row.size(); ++c) out += (c ? "," : "") + cell_csv(row[c]);
          out += "\n";
        }
        if (i + 1 < tables.size()) out += "\n";
        break;
      }
      case TableFormat::kJson:
      case TableFormat::kHtml: break;
    }
  }
  return out;
}

}  // namespace rths
