// A controller written in Python, for the Python module (docs/python.md): an object with
// `update()` wrapped as an rths::Controller, and the controller type "python" a study names it
// by (`type = "python"`, `script`, `class`), which the module registers when it is imported.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>

#include "rths/control/controller.hpp"
#include "rths/control/controller_registry.hpp"

namespace rths::python {

/// The object's interface: `states` (the size of its discrete state, default 0), optionally
/// `initialize()` (the initial state, default zeros) and
/// `update(t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state)`, called once per tick with the
/// samples of the tick and the state as a list it may change in place, returning the command
/// y_gc (m), held over the step.
///
/// Discrete state: the object's `states` values, then the held command. No continuous state.
/// The object itself must keep no state between ticks that changes the command (one object
/// serves every run). It runs on the 1-lane path, taking the GIL for each call, so its runs go one
/// at a time whatever the thread count. Python errors become std::runtime_error (the run's status
/// is "error", with the message).
class PythonController final : public Controller, public OneRunAtATime {
 public:
  /// Throws InputError when `update` is missing or not callable, or `states` is out of 0..100000.
  explicit PythonController(pybind11::object object);
  ~PythonController() override;
  std::string name() const override { return name_; }
  int num_discrete_states() const override { return states_ + 1; }
  void initialize(std::span<double> xc, std::span<double> xd) const override;
  void update_discrete(const ControllerInputs& in, std::span<const double> xc, std::span<double> xd) const override;
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override;
  std::mutex& run_mutex() const override { return run_mutex_; }
  void begin_run() const override;
  void end_run() const override;

 private:
  std::string size_message(const char* what, std::size_t n) const;
  pybind11::object object_, update_;
  int states_ = 0;
  std::string name_;
  mutable std::mutex run_mutex_;
};

/// The registry entry "python": parameters `script` (a .py file, resolved against the study's
/// folder and part of its identity) and `class` (the name of a class it defines, built with no
/// arguments). Building runs the script (runpy.run_path) under the GIL.
ControllerType python_controller_type();

}  // namespace rths::python
