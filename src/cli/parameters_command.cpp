// `rths parameters`: the plant parameters a study may make uncertain, as declared once in
// rths/plant/plant_parameter_schema.hpp.
#include <fmt/core.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/plant/plant_parameter_schema.hpp"

namespace rths::cli {
namespace {

struct ParametersArgs {
  std::string format = "text";
};

int run_parameters(const ParametersArgs& a) {
  const OutputFormat format = format_of(a.format);
  if (format == OutputFormat::kMarkdown) {
    fmt::print("{}", plant_parameters_markdown());
  } else if (format == OutputFormat::kJson) {
    fmt::print("{}", plant_parameters_json());
  } else {
    fmt::print("{}", plant_parameters_text());
  }
  return 0;
}

}  // namespace

Command add_parameters_command(CLI::App& app) {
  auto args = std::make_shared<ParametersArgs>();
  CLI::App* sub = app.add_subcommand(
      "parameters",
      "List the plant parameters a study may make uncertain ([parameters.NAME], rths simulate --NAME): symbol, "
      "unit, nominal value, the benchmark's distribution and where each enters the model (docs/model.md §2). "
      "a3, beta1, beta2 and ke are sampled by every study; the others are fixed at their nominal values unless "
      "a study gives them a distribution.");
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown, OutputFormat::kJson});
  return [args] { return run_parameters(*args); };
}

}  // namespace rths::cli
