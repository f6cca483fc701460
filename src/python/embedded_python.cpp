// librths_python.so: controllers written in Python for the rths command and the MEX gateway
// (control/python_support.hpp). It embeds the interpreter this rths was built for, registers the
// controller type "python" (python_controller.hpp) and hands the GIL back, so that the runs'
// threads take it one call at a time. The interpreter is never finalized: the controllers a
// study holds may outlive main(), and each takes the GIL to go.
#include <pybind11/embed.h>

#include <cstdio>
#include <exception>

#include "control/python_support.hpp"
#include "python/python_controller.hpp"
#include "rths/control/controller_registry.hpp"

namespace py = pybind11;

extern "C" __attribute__((visibility("default"))) int rths_python_support_register(char* message, unsigned long size) {
  try {
    if (!Py_IsInitialized()) {
      py::initialize_interpreter(false);  // no signal handlers: Ctrl-C stays rths's
      PyEval_SaveThread();                // the GIL is taken per call from now on
    }
    py::gil_scoped_acquire gil;
    if (!rths::find_controller_type(rths::kPythonControllerType)) {
      rths::register_controller_type(rths::python::python_controller_type());
    }
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(message, size, "%s", e.what());
    return 1;
  }
}
