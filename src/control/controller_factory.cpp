#include "rths/control/controller_factory.hpp"

#include <stdexcept>

#include "rths/control/controller_registry.hpp"
#include "rths/control/plugin_loader.hpp"
#include "rths/error.hpp"

namespace rths {

std::shared_ptr<Controller> make_controller(const ControllerSpec& spec, const ControllerContext& context) {
  if (!spec.plugin.empty()) {
    auto controller = load_plugin_controller(spec.plugin, context, spec.parameters);
    spec.parameters.require_all_read();  // a plug-in reads its parameters itself
    return controller;
  }
  const ControllerType* type = find_controller_type(spec.type);
  if (!type) {
    throw InputError("unknown controller '" + spec.type + "': expected " + controller_type_list() +
                     " or a plug-in (.so)");
  }
  try {
    return type->build(context, spec.parameters);
  } catch (const std::invalid_argument& e) {  // a controller's own consistency check
    throw InputError(spec.parameters.owner() + ": " + e.what());
  }
}

}  // namespace rths
