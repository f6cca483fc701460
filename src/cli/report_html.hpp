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
  std::vector<std::pair<std::string, std::vector<Table>>> tables;  ///< (heading, tables)
  std::string settings;                                     ///< the study file's text (shown as is)
};

/// Writes `out`/index.html, with the PNG figures found in `out`/figures (sorted by name).
void write_html_report(const std::filesystem::path& out, const HtmlReport& report);

/// `s` as a relative URL path segment: unreserved characters kept, the others %XX.
std::string url_escape(const std::string& s);

}  // namespace rths::cli
