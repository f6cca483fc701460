#include "control/python_support.hpp"

#include <dlfcn.h>

#include <array>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "rths/control/controller_registry.hpp"
#include "rths/io/data_paths.hpp"

namespace rths {

bool load_python_support(std::string* why) {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  if (find_controller_type(kPythonControllerType)) return true;
  const auto path = library_directory() / "librths_python.so";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (why) {
      *why = "this rths was built without Python support (pybind11-dev and python3-dev at build time); looked for " +
             path.string();
    }
    return false;
  }
  // RTLD_GLOBAL: the interpreter's symbols must be there for the extension modules a controller's
  // script imports (NumPy's among them). The module stays loaded, with its interpreter.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!module) {
    if (why) *why = "rths's Python support " + path.string() + " does not load: " + dlerror();
    return false;
  }
  auto* entry = reinterpret_cast<PythonSupportEntryPoint>(dlsym(module, kPythonSupportEntryPoint));
  if (!entry) {
    if (why) *why = path.string() + " has no " + kPythonSupportEntryPoint;
    return false;
  }
  std::array<char, 1024> message{};
  if (entry(message.data(), message.size()) != 0) {
    if (why) *why = "rths's Python support " + path.string() + ": " + message.data();
    return false;
  }
  return find_controller_type(kPythonControllerType) != nullptr;
}

}  // namespace rths
