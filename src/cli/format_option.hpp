// The --format option of every command, on rths::OutputFormat (rths/io/output_format.hpp): the
// names a command accepts come from one list, are checked while the command line is parsed
// (before any work starts), and "md" is "markdown" everywhere.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "rths/error.hpp"
#include "rths/io/output_format.hpp"

namespace rths::cli {

/// Adds `--format` to `sub`, storing the name given in `format` (its current value is the
/// default), accepting only `allowed`. `what` says what is formatted ("Tables on stdout").
inline CLI::Option* add_format_option(CLI::App* sub, std::string& format, std::vector<OutputFormat> allowed,
                                      const std::string& what = "Output") {
  const std::string list = output_format_list(allowed);
  const bool markdown = std::find(allowed.begin(), allowed.end(), OutputFormat::kMarkdown) != allowed.end();
  CLI::Validator check(
      [allowed](std::string& value) -> std::string {
        try {
          parse_output_format_among(value, allowed, "");  // CLI11 names the option
          return {};
        } catch (const InputError& e) {
          return e.what();
        }
      },
      "FORMAT");
  return sub->add_option("--format", format, what + ": " + list + (markdown ? " (md = markdown)" : ""))
      ->capture_default_str()
      ->check(check);
}

/// The format of a --format value that add_format_option accepted.
inline OutputFormat format_of(const std::string& name) { return *parse_output_format(name); }

}  // namespace rths::cli
