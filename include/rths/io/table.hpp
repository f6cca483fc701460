// A small table model and its renderings (aligned text, Markdown, CSV, LaTeX booktabs, JSON),
// shared by `rths summary`, `rths sensitivity`, `rths tune` and the reports.
//
// Cells hold numbers, not text: text, Markdown and LaTeX show a number with its `digits`
// decimals, CSV and JSON write it so that it reads back to the same double (shortest
// round-trip), and counts are integers everywhere.
//
// LaTeX output starts with one line `% requires: booktabs[, longtable]` and compiles in a plain
// portrait article: tables of more than kLatexFloatRows rows are longtables that break across
// pages (caption repeated as "continued"), the others floats; numbers are set in math mode,
// mean ± std as `$m \pm s$`; every text (labels, titles, headers) is escaped.
#pragma once

#include "rths/io/output_format.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rths {

/// The tables' formats are rths's output formats (rths/io/output_format.hpp).
using TableFormat = OutputFormat;

/// The smallest p-value tables print as a number (statistics packages' convention).
inline constexpr double kPValueFloor = 1e-16;

/// One cell: a text, a number, a count, or a mean ± spread pair (kLatex: markup the LaTeX
/// layout composes, e.g. an interval "[low, high]").
struct Cell {
  enum class Kind { kText, kNumber, kCount, kPlusMinus, kLatex };
  Kind kind = Kind::kText;
  std::string text;      ///< kText: the text (escaped for LaTeX when rendered)
  double value = 0.0;    ///< kNumber, kPlusMinus: the number (NaN shows as "-" / null)
  double spread = 0.0;   ///< kPlusMinus: the ± part
  std::int64_t count = 0;  ///< kCount
  int digits = 3;        ///< decimals shown in text, Markdown and LaTeX (0..17)
  bool scientific = false;  ///< kNumber: shown as d.dde±xx (p-values)
  std::string latex_note;   ///< LaTeX only: a superscript mark after the cell (explained in the caption)

  Cell() = default;
  Cell(std::string s) : text(std::move(s)) {}  // NOLINT: text cells from strings
  Cell(const char* s) : text(s) {}            // NOLINT
  static Cell number(double v, int digits = 3);
  /// A probability in scientific notation, 2 decimals; below kPValueFloor it shows as
  /// "< 1e-16" (text, Markdown) or $<10^{-16}$ (LaTeX): no test statistic supports more
  /// precision than that. CSV and JSON keep the value.
  static Cell p_value(double p);
  /// A probability of failure in scientific notation, 2 decimals ("8.4e-03"), and a plain 0 when
  /// it is 0 (no failure found). CSV and JSON keep the value.
  static Cell probability(double p);
  static Cell integer(std::int64_t n);
  static Cell plus_minus(double mean, double spread, int digits);

  bool is_numeric() const { return kind != Kind::kText; }
  /// The cell as text, Markdown or LaTeX shows it (LaTeX: escaped, numbers in math mode).
  std::string display(TableFormat format) const;
};

/// Decimals that show a value to the first significant digit of its uncertainty `u` (e.g. the
/// half-width of its 95 % interval), the digits beyond being noise: u = 0.035 → 2, u = 0.35 → 1,
/// u = 3.5 → 0; `fallback` when u is zero or not finite; at most 6.
int decimals_for_uncertainty(double u, int fallback = 3);

struct Table {
  std::string title;                     ///< caption / heading (plain text; escaped for LaTeX)
  std::string label;                     ///< LaTeX \label (optional)
  std::vector<std::string> headers;      ///< plain text; JSON keys and CSV header
  /// LaTeX markup for the headers when given (e.g. "$J_1$ (ms)"); otherwise headers are escaped.
  std::vector<std::string> latex_headers;
  std::vector<std::vector<Cell>> rows;
  /// Row indices before which LaTeX draws \midrule and text a blank line (groups).
  std::vector<std::size_t> group_starts;
  /// Optional heading of each group (same length as group_starts): a row of its own spanning
  /// the table in LaTeX and text, e.g. "PI-P, Case 1, El Centro".
  std::vector<std::string> group_titles;
  /// JSON: "partial": true (the title says how many runs the table covers).
  bool partial = false;
  /// LaTeX only: the first this many (text) columns become group headings ("PI-P, Case 1,
  /// El Centro") over the rows that share them, instead of columns, so that the table fits.
  std::size_t latex_group_columns = 0;
  /// LaTeX only: columns left out (their value is in the caption).
  std::vector<std::size_t> latex_hidden_columns;
  /// LaTeX only: a (low, high) column pair shown as one column "[low, high]" under a header.
  struct Interval {
    std::size_t low_column = 0;  ///< the high bound is the next column
    std::string latex_header;
  };
  std::vector<Interval> latex_intervals;
  /// LaTeX only: value columns c whose columns c + 1 and c + 2 are a symmetric interval about
  /// the value (a mean's t interval): shown as one column "value ± (high − low)/2".
  std::vector<std::size_t> latex_plus_minus;
  /// LaTeX only: the caption when it must say something of the LaTeX layout (a mark that
  /// replaces a hidden column); `title` otherwise.
  std::string latex_title;
};

/// Tables of more than this many rows are LaTeX longtables; fewer are floats.
inline constexpr std::size_t kLatexFloatRows = 40;

/// Renders tables one after another in the format. JSON: an array of {title, columns, rows}
/// (and "partial" when set), a row an object keyed by column.
std::string render(const std::vector<Table>& tables, TableFormat format);

/// Escapes LaTeX specials (_ % & # $ { } ~ ^ \ < > |) for text mode, and writes the few non-ASCII
/// symbols rths puts in titles (± × · ≤ ≥ − ² μ) as math.
std::string latex_escape(std::string_view s);
/// Text for HTML element content or a quoted attribute: & < > " ' as entities.
std::string html_escape(std::string_view s);

}  // namespace rths
