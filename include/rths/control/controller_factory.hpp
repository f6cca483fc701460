// Builds the built-in controllers by name. Campaigns and the CLI describe a controller as a
// ControllerSpec; plug-ins will extend this with their own entries.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"

namespace rths {

struct ControllerSpec {
  std::string type = "pi-p";          ///< "pi-p" or "smc"
  PiPController::Options pi_p;        ///< used when type == "pi-p"
  SmcController::Options smc;         ///< used when type == "smc"
};

/// Names make_controller accepts.
std::vector<std::string> builtin_controller_names();

/// Throws InputError for an unknown type (listing the known ones) or invalid options.
std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, const ControllerContext& context);

}  // namespace rths
