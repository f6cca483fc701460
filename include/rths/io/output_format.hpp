// The output formats of rths's tables and listings, declared once: one enum, one spelling each,
// one parser. `--format` of every command takes these names ("md" is accepted everywhere as
// another spelling of "markdown") and refuses the ones a command cannot write, naming those it can.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace rths {

enum class OutputFormat {
  kText,      ///< aligned columns for a terminal, rounded for reading
  kMarkdown,  ///< GitHub-flavoured tables
  kLatex,     ///< booktabs tables that compile in a plain article
  kCsv,       ///< every double to the bit, counts as integers
  kJson,      ///< every double to the bit, null for NaN
  kHtml,      ///< <table> elements, rounded as text, every text escaped (the report's index.html)
};

/// "text", "markdown", "latex", "csv", "json", "html".
std::string_view to_string(OutputFormat f);
/// The format named `s` (to_string's names, and "md" for markdown); std::nullopt otherwise.
std::optional<OutputFormat> parse_output_format(std::string_view s);
/// "text, markdown, latex, csv or json" for the formats given, for help texts and messages.
std::string output_format_list(std::span<const OutputFormat> formats);
/// The format named `s` if it is one of `allowed`; otherwise throws InputError naming `option`,
/// (unless empty), the value and the allowed formats.
OutputFormat parse_output_format_among(std::string_view s, std::span<const OutputFormat> allowed,
                                       std::string_view option = "--format");

}  // namespace rths
