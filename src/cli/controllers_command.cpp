// `rths controllers`: the controller types rths knows and every parameter they take.
#include <fmt/core.h>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"

namespace rths::cli {
namespace {

struct ControllersArgs {
  std::string type;
  std::string format = "text";
};

int run_controllers(const ControllersArgs& a) {
  const bool markdown = format_of(a.format) == OutputFormat::kMarkdown;
  if (a.type.empty()) {
    fmt::print("{}", markdown ? controller_types_markdown() : controller_types_text());
    return 0;
  }
  const ControllerType* t = find_controller_type(a.type);
  if (!t) throw InputError("unknown controller type '" + a.type + "': expected " + controller_type_list());
  if (markdown) {
    fmt::print("{}", t->parameters.markdown());
  } else {
    fmt::print("{}: {}\n{}", t->name, t->summary, t->parameters.text());
  }
  return 0;
}

}  // namespace

Command add_controllers_command(CLI::App& app) {
  auto args = std::make_shared<ControllersArgs>();
  CLI::App* sub = app.add_subcommand(
      "controllers",
      "List the controller types (" + controller_type_list() +
          ") with every parameter they take: kind, default, range, unit and meaning. Plug-ins document their own.");
  sub->add_option("type", args->type, "Only this type");
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kMarkdown});
  return [args] { return run_controllers(*args); };
}

}  // namespace rths::cli
