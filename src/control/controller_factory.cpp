#include "rths/control/controller_factory.hpp"

#include <stdexcept>

#include "rths/error.hpp"

namespace rths {

std::vector<std::string> builtin_controller_names() { return {"pi-p", "smc"}; }

std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, const ControllerContext& context) {
  try {
    if (spec.type == "pi-p") return std::make_unique<PiPController>(context, spec.pi_p);
    if (spec.type == "smc") return std::make_unique<SmcController>(context, spec.smc);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  throw InputError("unknown controller '" + spec.type + "': expected pi-p or smc");
}

}  // namespace rths
