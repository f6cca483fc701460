#include "rths/io/output_format.hpp"

#include <algorithm>

#include "rths/error.hpp"

namespace rths {

std::string_view to_string(OutputFormat f) {
  switch (f) {
    case OutputFormat::kText: return "text";
    case OutputFormat::kMarkdown: return "markdown";
    case OutputFormat::kLatex: return "latex";
    case OutputFormat::kCsv: return "csv";
    case OutputFormat::kJson: return "json";
    case OutputFormat::kHtml: return "html";
  }
  return "text";
}

std::optional<OutputFormat> parse_output_format(std::string_view s) {
  for (const auto f : {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kLatex, OutputFormat::kCsv,
                       OutputFormat::kJson, OutputFormat::kHtml}) {
    if (s == to_string(f)) return f;
  }
  if (s == "md") return OutputFormat::kMarkdown;
  return std::nullopt;
}

std::string output_format_list(std::span<const OutputFormat> formats) {
  std::string out;
  for (std::size_t i = 0; i < formats.size(); ++i) {
    if (i > 0) out += i + 1 == formats.size() ? " or " : ", ";
    out += to_string(formats[i]);
  }
  return out;
}

OutputFormat parse_output_format_among(std::string_view s, std::span<const OutputFormat> allowed,
                                       std::string_view option) {
  const auto f = parse_output_format(s);
  if (!f || std::find(allowed.begin(), allowed.end(), *f) == allowed.end()) {
    throw InputError((option.empty() ? std::string() : std::string(option) + " ") + "'" + std::string(s) + "': " +
                     (f ? "this command does not write " + std::string(to_string(*f)) + "; " : std::string()) +
                     "expected " + output_format_list(allowed));
  }
  return *f;
}

}  // namespace rths
