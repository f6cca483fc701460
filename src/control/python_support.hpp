// Controllers written in Python (type = "python") for programs that are not Python: the rths
// command and the MEX gateway. The Python module registers the type when it is imported; any
// other program gets it from librths_python.so, which this loads on first need: it starts an
// embedded interpreter (the Python rths was built for), registers the type and releases the GIL.
#pragma once

#include <string>

namespace rths {

/// The entry point librths_python.so exports: registers the "python" controller type (starting
/// the interpreter if none runs); 0 on success, else writes why into `message` (size bytes).
inline constexpr const char* kPythonSupportEntryPoint = "rths_python_support_register";
using PythonSupportEntryPoint = int (*)(char* message, unsigned long size);

/// Makes the "python" controller type available: true when it is registered (already, or now
/// from librths_python.so beside librths); false with the reason in `why` (the module was not
/// built, or it does not load), naming the path looked for.
bool load_python_support(std::string* why);

}  // namespace rths
