// The controller types rths knows by name. Each type is registered once (controller_registry.cpp
// lists the built-ins) with its parameter schema and a builder; after that the study reader,
// `rths simulate --controller`, `rths controllers`, --help texts and error messages know it.
// Plug-ins (rths/plugin.hpp) are not types of this registry: they are named by their file.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/control/parameter_schema.hpp"
#include "rths/simulation/run_record.hpp"

namespace rths {

/// One controller type.
struct ControllerType {
  std::string name;            ///< as in `type = "..."` and `--controller`
  std::string summary;         ///< one line, for listings
  ParameterSchema parameters;  ///< every parameter it takes
  /// Builds a controller from given parameters (checked against `parameters` by the builder).
  /// Throws InputError for bad parameters.
  std::function<std::shared_ptr<Controller>(const ControllerContext&, const ControllerParameters&)> build;
  /// Optional: what a controller this type built asks its user to check (e.g. "has unstable
  /// poles (...); it runs, but check the design"); the study reports them as warnings.
  std::function<std::vector<std::string>(const Controller&)> design_warnings;
  /// How its stability margins are obtained (margin_basis flags, docs/model.md §13), as
  /// `rths controllers` shows it; each run records what its own analysis found.
  std::uint8_t margin_basis = margin_basis::kLinearised;
};

/// The registry entry of a built-in controller class C: C::schema() (an OptionsSchema of
/// C::Options) declares the parameters, and C(context, options) builds it.
template <class C>
ControllerType controller_type(std::string name, std::string summary) {
  return {std::move(name), std::move(summary), C::schema().schema(),
          [](const ControllerContext& context, const ControllerParameters& given) -> std::shared_ptr<Controller> {
            return std::make_shared<C>(context, C::schema().read(given));
          },
          {},
          margin_basis::kLinearised};
}

/// Every registered type, in registration order (built-ins first): a snapshot taken under the
/// registry's lock (a type, once registered, stays where it is, so the pointers stay valid while
/// other threads register more).
std::vector<const ControllerType*> controller_types();
/// The type called `name`, or nullptr. Safe while another thread registers a type.
const ControllerType* find_controller_type(const std::string& name);
/// "pi-p, smc": the registered names, for messages and help.
std::string controller_type_list();
/// Every type's parameters as Markdown (a heading, the summary and ParameterSchema::markdown()
/// per type): the block docs/study-format.md holds, and `rths controllers --format markdown`.
std::string controller_types_markdown();
/// The same as plain text, for `rths controllers`.
std::string controller_types_text();

/// The type of controllers written in Python ("python"): registered by the Python module when
/// it is imported, unknown to the rths program, whose study reader says where it runs.
inline constexpr const char* kPythonControllerType = "python";

/// Adds a type (e.g. from a test or an embedding program) before any study is read. Throws
/// std::logic_error when the name is taken.
void register_controller_type(ControllerType type);

}  // namespace rths
