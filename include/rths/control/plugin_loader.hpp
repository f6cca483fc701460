// Loads controllers from plug-in shared libraries (dlopen) with an ABI handshake.
#pragma once

#include <filesystem>
#include <memory>

#include "rths/control/batched_controller.hpp"
#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"

namespace rths {

/// Opens `path`, checks the entry symbols and the ABI version, and builds the controller. The
/// library stays loaded as long as the returned controller lives. Throws InputError naming the
/// file: it does not exist, is not a shared library, has no rths entry symbol, was built for
/// another plug-in ABI, or its constructor failed (with the plug-in's message).
/// The batched form (batched_controller.hpp) of a controller loaded from a plug-in, or nullptr
/// when the plug-in has none (or `controller` is not from a plug-in).
const BatchedController* plugin_batched_form(const Controller& controller);

std::shared_ptr<Controller> load_plugin_controller(const std::filesystem::path& path, const ControllerContext& context,
                                                   const ControllerParameters& parameters);

}  // namespace rths
