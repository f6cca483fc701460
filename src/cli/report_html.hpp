// The report's index.html (`rths report ... --out DIR`): one page readable from the folder
// without a server — provenance, the tables as HTML, every figure of DIR/figures (relative
// links), the study's settings. Everything that comes from a file (names, labels, file names,
// the study text) is escaped.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rths/io/table.hpp"

namespace rths::cli {

struct HtmlReport {
  std::string title;                                        ///< e.g. "Study quickstart"
  std::vector<std::pair<std::string, std::string>> facts;   ///< provenance: (what, value), as text
  /// What the page opens on (the comparison of the controllers): (heading, tables), shown open,
  /// with `lead_figures` (file names in `out`/figures) after them.
  std::vector<std::pair<std::string, std::vector<Table>>> lead;
  std::vector<std::string> lead_figures;
  std::vector<std::pair<std::string, std::vector<Table>>> tables;  ///< (heading, tables); collapsed when there is a lead
  std::string settings;                                     ///< the study file's text (shown as is)
};

/// Writes `out`/index.html: the lead open, then every table group, the PNG figures found in
/// `out`/figures (sorted by name) and the study text, each in a <details> that opens on a click
/// when the page has a lead (open otherwise).
void write_html_report(const std::filesystem::path& out, const HtmlReport& report);

/// `s` as a relative URL path segment: unreserved characters kept, the others %XX.
std::string url_escape(const std::string& s);

}  // namespace rths::cli
