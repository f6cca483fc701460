#include "rths/control/plugin_loader.hpp"

#include <dlfcn.h>

#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/plugin.hpp"

namespace rths {

std::shared_ptr<Controller> load_plugin_controller(const std::filesystem::path& path, const ControllerContext& context,
                                                   const ControllerParameters& parameters) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(fmt::format("plug-in '{}' does not exist or is not a file", path.string()));
  }
  // A path without '/' would make dlopen search the library path instead of the file given.
  const std::string file = path.has_parent_path() ? path.string() : "./" + path.string();
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = ::dlerror();
    throw InputError(fmt::format("plug-in '{}' is not a loadable shared library: {}", path.string(),
                                 err ? err : "unknown error"));
  }
  std::shared_ptr<void> library(handle, [](void* h) { ::dlclose(h); });
  auto symbol = [&](const char* name) { return ::dlsym(handle, name); };
  auto* abi = reinterpret_cast<rths_plugin_abi_version_fn>(symbol("rths_plugin_abi_version"));
  if (!abi) {
    throw InputError(fmt::format("'{}' is not an rths controller plug-in: it has no entry symbol "
                                 "rths_plugin_abi_version (define one with RTHS_CONTROLLER_PLUGIN)",
                                 path.string()));
  }
  const int version = abi();
  if (version != RTHS_PLUGIN_ABI_VERSION) {
    throw InputError(fmt::format("plug-in '{}' was built for plug-in ABI version {}, but this rths ({}) uses version "
                                 "{}: rebuild it against this rths",
                                 path.string(), version, kVersion, RTHS_PLUGIN_ABI_VERSION));
  }
  auto* create = reinterpret_cast<rths_plugin_create_fn>(symbol("rths_plugin_create"));
  auto* destroy = reinterpret_cast<rths_plugin_destroy_fn>(symbol("rths_plugin_destroy"));
  if (!create || !destroy) {
    throw InputError(fmt::format("plug-in '{}' lacks rths_plugin_create or rths_plugin_destroy", path.string()));
  }
  char error[1024] = {0};
  Controller* raw = create(&context, &parameters, error, sizeof error);
  if (!raw) {
    throw InputError(fmt::format("plug-in '{}' failed to build its controller: {}", path.string(), error));
  }
  // The deleter keeps the library loaded until the controller is gone.
  return std::shared_ptr<Controller>(raw, [destroy, library](Controller* c) { destroy(c); });
}

}  // namespace rths
