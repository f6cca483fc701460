#include "python/python_controller.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <stdexcept>

#include "rths/control/parameter_schema.hpp"
#include "rths/error.hpp"

namespace py = pybind11;

namespace rths::python {

PythonController::PythonController(py::object object) : object_(std::move(object)) {
  if (!py::hasattr(object_, "update")) throw InputError("controller: the object has no update() method");
  update_ = object_.attr("update");
  if (!PyCallable_Check(update_.ptr())) throw InputError("controller: its update is not callable");
  if (py::hasattr(object_, "states")) {
    const long long n = object_.attr("states").cast<long long>();
    if (n < 0 || n > 100000) throw InputError("controller: states = " + std::to_string(n) + ", expected 0..100000");
    states_ = static_cast<int>(n);
  }
  name_ = py::str(py::type::of(object_).attr("__name__"));
}

PythonController::~PythonController() {
  if (!Py_IsInitialized()) {  // after the interpreter's end (a static holder): nothing to release
    update_.release();
    object_.release();
    return;
  }
  py::gil_scoped_acquire gil;  // the last reference may go from a thread without the GIL
  update_ = py::object();
  object_ = py::object();
}

void PythonController::initialize(std::span<double>, std::span<double> xd) const {
  py::gil_scoped_acquire gil;
  try {
    if (!py::hasattr(object_, "initialize")) return;
    const auto x0 = object_.attr("initialize")().cast<py::sequence>();
    if (static_cast<int>(py::len(x0)) != states_) throw std::runtime_error(size_message("initialize() returned", py::len(x0)));
    for (int i = 0; i < states_; ++i) xd[static_cast<std::size_t>(i)] = x0[static_cast<std::size_t>(i)].cast<double>();
  } catch (py::error_already_set& e) {
    throw std::runtime_error(name_ + ".initialize: " + e.what());  // the Python error, as text, under the GIL
  } catch (py::cast_error& e) {
    throw std::runtime_error(name_ + ".initialize: " + e.what());
  }
}

void PythonController::update_discrete(const ControllerInputs& in, std::span<const double>, std::span<double> xd) const {
  py::gil_scoped_acquire gil;
  try {
    py::list state(static_cast<std::size_t>(states_));
    for (int i = 0; i < states_; ++i) state[static_cast<std::size_t>(i)] = py::float_(xd[static_cast<std::size_t>(i)]);
    const py::object y = update_(in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, in.f_m_N, state);
    if (static_cast<int>(py::len(state)) != states_) throw std::runtime_error(size_message("update() left the state with", py::len(state)));
    for (int i = 0; i < states_; ++i) xd[static_cast<std::size_t>(i)] = state[static_cast<std::size_t>(i)].cast<double>();
    xd[static_cast<std::size_t>(states_)] = y.cast<double>();
  } catch (py::error_already_set& e) {
    throw std::runtime_error(name_ + ".update: " + e.what());
  } catch (py::cast_error& e) {
    throw std::runtime_error(name_ + ".update: expected a number (the command, m): " + e.what());
  }
}

double PythonController::evaluate(const ControllerInputs&, std::span<const double>, std::span<const double> xd,
                                  std::span<double>) const {
  return xd[static_cast<std::size_t>(states_)];
}

// pybind11 makes a Python thread state for a thread that has none when it takes the GIL, and
// frees it when it lets the GIL go: per tick, that cost some 20 us, twenty times the call. A run
// keeps its thread's state instead (one more reference from begin_run to end_run), so each tick
// only takes and gives back the GIL, and nothing is left behind when the run's thread ends.
void PythonController::begin_run() const {
  py::gil_scoped_acquire gil;
  gil.inc_ref();
}

void PythonController::end_run() const {
  py::gil_scoped_acquire gil;
  gil.dec_ref();  // the reference begin_run kept; the state goes with this scope's own
}

std::string PythonController::size_message(const char* what, std::size_t n) const {
  return std::string(what) + " " + std::to_string(n) + " values, expected states = " + std::to_string(states_);
}

ControllerType python_controller_type() {
  ParameterSchema schema(kPythonControllerType);
  schema.add({"script", ParameterKind::kPath, std::string(), {}, {}, "",
              "the Python file (.py) that defines the controller's class; part of the study's identity"});
  schema.add({"class", ParameterKind::kString, std::string(), {}, {}, "",
              "the name of the class, built with no arguments (docs/python.md lists its methods)"});
  auto build = [schema](const ControllerContext&, const ControllerParameters& given) -> std::shared_ptr<Controller> {
    schema.check_known(given);
    const std::string script = given.text("script", "");
    const std::string name = given.text("class", "");
    if (script.empty() || name.empty()) {
      throw InputError(given.owner() + ": expected keys 'script' (a .py file) and 'class' (the name of a class in it)");
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(script, ec)) {
      throw InputError(given.owner() + ": script '" + script + "' is not a file");
    }
    py::gil_scoped_acquire gil;
    try {
      const py::dict globals = py::module_::import("runpy").attr("run_path")(script, py::arg("run_name") = "rths_controller");
      if (!globals.contains(name)) {
        std::string defined;
        for (const auto& [k, v] : globals) {
          if (py::isinstance<py::type>(v)) defined += (defined.empty() ? "" : ", ") + std::string(py::str(k));
        }
        throw InputError(given.owner() + ": class '" + name + "' is not defined in " + script +
                         (defined.empty() ? " (it defines no class)" : " (its classes: " + defined + ")"));
      }
      return std::make_shared<PythonController>(globals[name.c_str()]());
    } catch (py::error_already_set& e) {
      throw InputError(given.owner() + ": " + script + ": " + e.what());
    }
  };
  return {kPythonControllerType,
          "a controller written in Python (docs/python.md); the Python module runs it, and the rths command and the "
          "MEX gateway embed the interpreter for it",
          schema, build, {}};
}

}  // namespace rths::python
