// Builds controllers by type name (controller_registry.hpp) or from a plug-in. Campaigns and the
// CLI describe a controller as a ControllerSpec: the type (or plug-in path) and its parameters.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"

namespace rths {

struct ControllerSpec {
  std::string type = "pi-p";        ///< a registered type (controller_registry.hpp); ignored when `plugin` is set
  std::filesystem::path plugin;     ///< shared library of a plug-in controller (see rths/plugin.hpp)
  ControllerParameters parameters;  ///< e.g. kp, ki (pi-p); lambda, eta, kalman_q … (smc); output, block (blocks)
};

/// Builds the controller; every parameter given must be one it takes. Throws InputError for an
/// unknown type (listing the known ones), invalid or unknown parameters, or plug-in failures.
std::shared_ptr<Controller> make_controller(const ControllerSpec& spec, const ControllerContext& context);

}  // namespace rths
