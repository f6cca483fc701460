#include "rths/control/controller_factory.hpp"

#include <stdexcept>

#include "rths/control/pi_p_controller.hpp"
#include "rths/control/plugin_loader.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/error.hpp"

namespace rths {

std::vector<std::string> builtin_controller_names() { return {"pi-p", "smc"}; }

std::shared_ptr<Controller> make_controller(const ControllerSpec& spec, const ControllerContext& context) {
  std::shared_ptr<Controller> controller;
  if (!spec.plugin.empty()) {
    controller = load_plugin_controller(spec.plugin, context, spec.parameters);
  } else {
    try {
      if (spec.type == "pi-p") {
        controller = std::make_shared<PiPController>(context, PiPController::options_from(spec.parameters));
      } else if (spec.type == "smc") {
        controller = std::make_shared<SmcController>(context, SmcController::options_from(spec.parameters));
      } else {
        throw InputError("unknown controller '" + spec.type + "': expected pi-p, smc or a plug-in (.so)");
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(spec.parameters.owner() + ": " + e.what());
    }
  }
  spec.parameters.require_all_read();
  return controller;
}

}  // namespace rths
