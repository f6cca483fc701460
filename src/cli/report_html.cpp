#include "report_html.hpp"

#include <algorithm>
#include <cctype>
#include <fmt/core.h>
#include <unistd.h>

#include "rths/io/text_file.hpp"
#include "rths/version.hpp"
#include "util/utc_time.hpp"

namespace rths::cli {
namespace {

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; max-width: 72rem; margin: 1.5rem auto; padding: 0 1rem; color: #222; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.8rem 0 1.6rem; font-size: 0.85rem; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3rem; max-width: 60rem; }
th, td { padding: 0.15rem 0.5rem; border-bottom: 1px solid #e4e4e4; text-align: left; }
th { border-bottom: 2px solid #888; } .num { text-align: right; font-variant-numeric: tabular-nums; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 0.2rem 1rem; }
dl.facts dt { font-weight: bold; } dl.facts dd { margin: 0; }
figure { display: inline-block; margin: 0.5rem; vertical-align: top; }
figure img { max-width: 34rem; border: 1px solid #eee; } figcaption { font-size: 0.8rem; color: #555; }
pre { background: #f6f6f6; padding: 0.8rem; overflow-x: auto; font-size: 0.8rem; }
.missing { color: #a00; font-weight: bold; }
details > summary { cursor: pointer; } details > summary h2 { display: inline-block; margin-top: 1.2rem; }
</style>)";

/// Counts the figures that loaded (body data-images, data-images-loaded) and says so on the page
/// when some did not: a report moved without its figures folder shows it.
constexpr const char* kImageCheck = R"(<script>
window.addEventListener('load', function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; i++) { if (images[i].complete && images[i].naturalWidth > 0) loaded++; }
  document.body.setAttribute('data-images', String(images.length));
  document.body.setAttribute('data-images-loaded', String(loaded));
  if (loaded < images.length) {
    var p = document.createElement('p');
    p.className = 'missing';
    p.textContent = (images.length - loaded) + ' of ' + images.length + ' figures did not load (is the figures folder beside this page?)';
    document.body.insertBefore(p, document.body.firstChild);
  }
});
</script>)";

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace

std::string url_escape(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') out += static_cast<char>(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

void write_html_report(const std::filesystem::path& out, const HtmlReport& r) {
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                     html_escape(r.title) + "</title>\n" + kStyle + "\n" + kImageCheck + "\n</head>\n<body>\n";
  page += "<h1>" + html_escape(r.title) + "</h1>\n<dl class=\"facts\">\n";
  auto facts = r.facts;
  facts.emplace_back("report", fmt::format("made by rths {} on {} at {}", kVersion, host_name(), utc_now()));
  for (const auto& [what, value] : facts) page += "<dt>" + html_escape(what) + "</dt><dd>" + html_escape(value) + "</dd>\n";
  page += "</dl>\n";
  const auto figure = [&](const std::string& f) {
    const std::string stem = f.substr(0, f.size() - 4);
    std::error_code ec;
    // The PDF beside the PNG only when the plotting script wrote one.
    const bool pdf = std::filesystem::is_regular_file(out / "figures" / (stem + ".pdf"), ec);
    return "<figure><a href=\"figures/" + html_escape(url_escape(f)) + "\"><img src=\"figures/" +
           html_escape(url_escape(f)) + "\" alt=\"" + html_escape(stem) + "\" loading=\"eager\"></a><figcaption>" +
           html_escape(stem) +
           (pdf ? " (<a href=\"figures/" + html_escape(url_escape(stem + ".pdf")) + "\">PDF</a>)" : std::string()) +
           "</figcaption></figure>\n";
  };
  // A section: open without a lead; with one, a <details> the reader opens.
  const bool collapse = !r.lead.empty();
  const auto section = [&](const std::string& heading, const std::string& body) {
    if (!collapse) return "<h2>" + html_escape(heading) + "</h2>\n" + body;
    return "<details>\n<summary><h2>" + html_escape(heading) + "</h2></summary>\n" + body + "</details>\n";
  };
  std::error_code ec;
  std::vector<std::string> shown;
  for (const auto& [heading, tables] : r.lead) page += "<h2>" + html_escape(heading) + "</h2>\n" + render(tables, TableFormat::kHtml);
  for (const auto& f : r.lead_figures) {
    if (std::filesystem::is_regular_file(out / "figures" / f, ec)) {
      page += figure(f);
      shown.push_back(f);
    }
  }
  for (const auto& [heading, tables] : r.tables) page += section(heading, render(tables, TableFormat::kHtml));
  std::vector<std::string> figures;
  for (const auto& e : std::filesystem::directory_iterator(out / "figures", ec)) {
    const auto name = e.path().filename().string();
    if (e.path().extension() == ".png" && std::find(shown.begin(), shown.end(), name) == shown.end()) figures.push_back(name);
  }
  std::sort(figures.begin(), figures.end());
  if (!figures.empty()) {
    std::string body;
    for (const auto& f : figures) body += figure(f);
    page += section(collapse ? "All figures" : "Figures", body);
  }
  if (!r.settings.empty()) page += section("Study file", "<pre>" + html_escape(r.settings) + "</pre>\n");
  page += "</body>\n</html>\n";
  write_text_file(out / "index.html", page, "report page");
}

}  // namespace rths::cli
