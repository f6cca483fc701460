// The Python module rths._rths (pybind11): the engine's runs, studies and files for Python. The
// package rths (python/rths/__init__.py) wraps it; docs/python.md documents both. Every run goes
// through rths::api::Engine or the campaign runner, so Python gets the bits `rths simulate` and
// `rths run` get. Long calls release the GIL and poll for Ctrl-C from the calling thread.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <future>
#include <map>
#include <memory>
#include <thread>
#include <toml.hpp>

#include "rths/api/engine.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/results_so_far.hpp"
#include "rths/campaign/run_replay.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/io/run_export.hpp"
#include "rths/io/table.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/reliability/reliability_tables.hpp"
#include "rths/stats/summary.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/stability/stability_study.hpp"
#include "rths/study/study.hpp"
#include "rths/version.hpp"
#include "python/python_controller.hpp"
#include "util/interruption.hpp"

namespace py = pybind11;
using namespace rths;

namespace {

/// Runs `work` on another thread with the GIL released, checking every 100 ms for Ctrl-C (on the
/// main thread, which holds the interpreter's signal handling) or rths.interrupt() (any thread).
/// Then `on_interrupt` is called, the work is waited for, and KeyboardInterrupt raised.
template <class Result>
Result run_interruptible(std::function<Result()> work, const std::function<void()>& on_interrupt) {
  interruption::clear();  // a request is for the call running when it is made
  auto future = std::async(std::launch::async, std::move(work));
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (interrupted) continue;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
      } else if (interruption::requested()) {
        interrupted = true;
        PyErr_SetNone(PyExc_KeyboardInterrupt);
      }
      if (interrupted) {
        interruption::request(SIGINT);  // what the runner and the test hooks poll
        on_interrupt();
      }
    }
  }
  if (!interrupted && interruption::requested()) {  // asked for after the last look
    interrupted = true;
    PyErr_SetNone(PyExc_KeyboardInterrupt);
  }
  if (interrupted) {
    try {
      future.get();
    } catch (...) {
    }
    interruption::clear();
    throw py::error_already_set();  // the KeyboardInterrupt set above
  }
  return future.get();
}

ControllerParameters::Value parameter_value(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<long long>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__float__") && !py::isinstance<py::str>(v)) return v.cast<double>();  // numpy scalars
  throw InputError("params: '" + name + "' = " + py::repr(v).cast<std::string>() +
                   ": expected a number, an integer, true/false or a text");
}

/// controller="smc" | {"type": "smc", ...params} | {"plugin": "lib.so", ...} | {"study": "s.toml", "label": "X"}
/// | an object with update() (a controller written in Python).
api::ControllerChoice controller_choice(const py::object& controller, const py::dict& params) {
  api::ControllerChoice c;
  if (!py::isinstance<py::str>(controller) && !py::isinstance<py::dict>(controller) && py::hasattr(controller, "update")) {
    if (py::len(params) != 0) throw InputError("params: a controller object takes its parameters itself");
    c.object = std::make_shared<const python::PythonController>(controller);
    return c;
  }
  if (py::isinstance<py::str>(controller)) {
    c.type = controller.cast<std::string>();
  } else if (py::isinstance<py::dict>(controller)) {
    for (const auto& [k, v] : controller.cast<py::dict>()) {
      const std::string key = py::str(k);
      if (key == "type") c.type = py::str(v);
      else if (key == "plugin") c.plugin = std::string(py::str(v));
      else if (key == "study") c.study = std::string(py::str(v));
      else if (key == "label") c.label = py::str(v);
      else c.parameters.emplace_back(key, parameter_value(key, v));
    }
  } else {
    throw InputError("controller: expected a type name such as \"smc\" or a dict ({\"plugin\": \"lib.so\"}, "
                     "{\"study\": \"s.toml\", \"label\": \"PI-P\"}), got " + py::repr(controller).cast<std::string>());
  }
  for (const auto& [k, v] : params) {
    const std::string key = py::str(k);
    c.parameters.emplace_back(key, parameter_value(key, v));
  }
  return c;
}

std::string case_text(const py::object& c) {
  if (py::isinstance<py::bool_>(c)) throw InputError("case: expected 1, 2, 3, 4 or a case file, got a bool");
  if (py::isinstance<py::int_>(c)) return std::to_string(c.cast<long long>());
  if (py::isinstance<py::str>(c) || py::hasattr(c, "__fspath__")) return py::str(c);
  throw InputError("case: expected 1, 2, 3, 4 or a case file, got " + py::repr(c).cast<std::string>());
}

api::RunSettings settings(const py::object& controller, const py::object& case_, const py::object& motion,
                          const py::dict& params, const std::string& fidelity, double intensity,
                          const std::string& tracking_signal, std::optional<double> plant_gain) {
  api::RunSettings s;
  s.controller = controller_choice(controller, params);
  s.case_name = case_text(case_);
  s.motion = py::str(motion);
  s.fidelity = fidelity;
  s.intensity = intensity;
  s.tracking_signal = tracking_signal;
  s.plant_gain = plant_gain;
  return s;
}

/// One run's outcome; the histories stay in the engine's buffers (NumPy arrays view them).
struct PyResult {
  std::shared_ptr<const SimulationResult> run;
  std::string controller, case_name, motion;
  PlantParameters plant;
  double run_seconds = 0.0;  ///< wall time of the engine's run alone
};

py::array_t<double> view(const std::shared_ptr<const SimulationResult>& owner, const TickSeries& s) {
  auto* keep = new std::shared_ptr<const SimulationResult>(owner);
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<const SimulationResult>*>(p); });
  py::array_t<double> a({static_cast<py::ssize_t>(s.size())}, {static_cast<py::ssize_t>(sizeof(double))}, s.data(), base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;  // read-only view
  return a;
}

py::object history_of(const PyResult& r) {
  if (!r.run->history) return py::none();
  const TimeHistory& h = *r.run->history;
  py::dict d;
  d["t_s"] = view(r.run, h.t_s);
  d["x1_m"] = view(r.run, h.x1_m);
  d["x2_m"] = view(r.run, h.x2_m);
  d["x3_m"] = view(r.run, h.x3_m);
  d["x_m_m"] = view(r.run, h.x_m_m);
  d["f_m_N"] = view(r.run, h.f_m_N);
  d["y_gc_m"] = view(r.run, h.y_gc_m);
  for (std::size_t i = 0; i < h.signal_info.size() && i < h.signals.size(); ++i) {
    d[py::str(h.signal_info[i].name)] = view(r.run, h.signals[i]);
  }
  return d;
}

py::dict criteria_of(const RunRecord& r) {
  py::dict d;
  for (int j = 0; j < kNumCriteria; ++j) d[py::str("J" + std::to_string(j + 1))] = r.criteria[j];
  return d;
}

py::dict plant_of(const PlantParameters& p) {
  py::dict d;
  for (const auto& info : plant_parameter_schema()) d[py::str(info.name)] = info.value_in(p);
  d["plant_gain"] = p.command_gain;
  return d;
}

std::vector<std::pair<std::string, double>> plant_values(const py::dict& plant) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [k, v] : plant) {
    const std::string name = py::str(k);
    if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v) && !py::hasattr(v, "__float__")) {
      throw InputError("plant: '" + name + "' = " + py::repr(v).cast<std::string>() + ": expected a number");
    }
    out.emplace_back(name, v.cast<double>());
  }
  return out;
}

/// X as a C-contiguous float64 matrix with `columns` columns; InputError naming X otherwise.
py::array_t<double, py::array::c_style> matrix_of(const py::object& x, std::size_t columns) {
  py::array a = py::array::ensure(x);
  if (!a) throw InputError("X: expected a 2-D array of real numbers (rows = plants, columns = parameters)");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw InputError("X: expected real numbers, got dtype " + py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() != 2) throw InputError("X: expected a 2-D array (rows = plants), got " + std::to_string(a.ndim()) + " dimensions");
  if (static_cast<std::size_t>(a.shape(1)) != columns) {
    throw InputError("X: " + std::to_string(a.shape(1)) + " columns for " + std::to_string(columns) +
                     " parameters (one column per name in parameters)");
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// A Python dict (a study's keys) as TOML, through toml11: the study reader then checks it.
toml::value toml_of(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return toml::value(v.cast<bool>());
  if (py::isinstance<py::int_>(v)) return toml::value(v.cast<std::int64_t>());
  if (py::isinstance<py::float_>(v)) return toml::value(v.cast<double>());
  if (py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__")) return toml::value(std::string(py::str(v)));
  if (py::isinstance<py::dict>(v)) {
    toml::table t;
    for (const auto& [k, x] : v.cast<py::dict>()) {
      const std::string name = py::str(k);
      t[name] = toml_of(x, key.empty() ? name : key + "." + name);
    }
    return toml::value(t);
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    for (const auto& x : v) a.push_back(toml_of(x, key));
    return toml::value(a);
  }
  if (py::hasattr(v, "__float__")) return toml::value(v.cast<double>());
  throw InputError("study key '" + key + "': " + py::repr(v).cast<std::string>() +
                   " is not a TOML value (bool, int, float, str, list or dict)");
}

/// A message of the study reader about a text rths wrote (a dict's TOML): without "SOURCE:LINE: ".
std::string without_generated_position(std::string message, const std::string& source) {
  if (message.rfind(source + ":", 0) == 0) {
    const auto colon = message.find(": ", source.size());
    if (colon != std::string::npos) return message.substr(colon + 2);
  }
  return message;
}

struct PyStudy {
  std::shared_ptr<Study> study;
};

py::dict run_summary(const CampaignRunSummary& s) {
  py::dict d;
  d["runs"] = s.runs_total;
  d["runs_already_done"] = s.runs_already_done;
  d["runs_done_now"] = s.runs_done_now;
  d["runs_not_ok"] = s.runs_not_ok;
  d["seconds"] = s.seconds;
  d["complete"] = s.complete;
  d["output"] = s.output.string();
  return d;
}

py::list controllers_list() {
  py::list out;
  for (const ControllerType* t : controller_types()) {
    py::list params;
    for (const auto& p : t->parameters.parameters()) {
      py::dict d;
      d["name"] = p.name;
      d["kind"] = std::string(to_string(p.kind));
      d["default"] = p.default_text();
      d["range"] = p.range_text();
      d["unit"] = p.unit;
      d["description"] = p.description;
      params.append(d);
    }
    py::dict d;
    d["type"] = t->name;
    d["summary"] = t->summary;
    d["parameters"] = params;
    out.append(d);
  }
  return out;
}

}  // namespace

namespace {

/// rths.Result: one run's outcome, read-only.
void bind_result(py::module_& m) {
  py::class_<PyResult>(m, "Result", "One run's outcome: status, criteria, margins, the plant and, when asked, the histories.")
      .def_property_readonly("status", [](const PyResult& r) { return std::string(to_string(r.run->status)); },
                             "\"ok\", \"force_limit\", \"diverged\" or \"error\"")
      .def_property_readonly("message", [](const PyResult& r) { return r.run->message; }, "why a run stopped")
      .def_property_readonly("criteria", [](const PyResult& r) { return criteria_of(*r.run); },
                             "J1..J9 (J1 in ms, the others in %; NaN when the run did not finish)")
      .def_property_readonly("force_margin", [](const PyResult& r) { return r.run->force_margin; })
      .def_property_readonly("command_margin", [](const PyResult& r) { return r.run->command_margin; })
      .def_property_readonly("stability_margin", [](const PyResult& r) { return r.run->stability_margin_per_s; },
                             "the linearised loop's stability margin, 1/s (<= 0 unstable; docs/model.md section 13)")
      .def_property_readonly("delay_margin_ms", [](const PyResult& r) { return r.run->delay_margin_ms; },
                             "the added command delay that destabilises the linearised loop, ms (inf: none)")
      .def_property_readonly("margin_basis", [](const PyResult& r) { return margin_basis_text(r.run->margin_basis); },
                             "how the margins were obtained: exact, linearised, non-smooth, frozen (or a sum, "
                             "\"non-smooth+frozen\"), unknown")
      .def_property_readonly("delay_tolerance_ms", [](const PyResult& r) { return r.run->delay_tolerance_ms; },
                             "the largest added command delay with which the run still finishes ok, by simulation, "
                             "ms (NaN unless delay_tolerance=True)")
      .def_property_readonly("delay_tolerance_capped", [](const PyResult& r) { return r.run->delay_tolerance_capped; },
                             "True when the run is ok at the search's cap (its tolerance is at least that)")
      .def_property_readonly("peak_force_N", [](const PyResult& r) { return r.run->peak_force_N; })
      .def_property_readonly("stop_time_s", [](const PyResult& r) { return r.run->stop_time_s; })
      .def_property_readonly("ticks", [](const PyResult& r) { return r.run->ticks; })
      .def_property_readonly("plant", [](const PyResult& r) { return plant_of(r.plant); }, "the plant's parameters")
      .def_property_readonly("controller", [](const PyResult& r) { return r.controller; })
      .def_property_readonly("run_seconds", [](const PyResult& r) { return r.run_seconds; },
                             "wall time of the run itself in the engine, s (the rest of the call is Python's)")
      .def_property_readonly("history", &history_of,
                             "dict of read-only NumPy arrays viewing the run's buffers (None unless history=True)")
      .def("__repr__", [](const PyResult& r) {
        return "<rths.Result " + r.controller + " case " + r.case_name + " " + r.motion + ": " +
               std::string(to_string(r.run->status)) + ">";
      });
}

/// rths.simulate and rths.evaluate: runs of one controller, case and motion through the engine.
void bind_runs(py::module_& m) {
  m.def(
      "simulate",
      [](const py::object& controller, const py::object& case_, const py::object& motion, const py::dict& plant,
         const py::dict& params, std::uint64_t seed, bool history, const std::string& fidelity, double intensity,
         const std::string& tracking_signal, std::optional<double> plant_gain, bool delay_tolerance) {
        const auto engine = api::shared_engine(settings(controller, case_, motion, params, fidelity, intensity, tracking_signal, plant_gain));
        const auto values = plant_values(plant);
        PyResult r;
        r.plant = engine->plant(values);
        r.controller = engine->controller_label();
        r.case_name = case_text(case_);
        r.motion = py::str(motion);
        {
          py::gil_scoped_release release;
          const auto start = std::chrono::steady_clock::now();
          r.run = std::make_shared<const SimulationResult>(engine->simulate(r.plant, seed, history, delay_tolerance));
          r.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        return r;
      },
      py::arg("controller"), py::arg("case") = py::int_(1), py::arg("motion") = "el-centro", py::arg("plant") = py::dict(),
      py::arg("params") = py::dict(), py::arg("seed") = 1, py::arg("history") = false, py::arg("fidelity") = "exact",
      py::arg("intensity") = 0.4, py::arg("tracking_signal") = "measured", py::arg("plant_gain") = py::none(),
      py::arg("delay_tolerance") = false);

  m.def(
      "evaluate",
      [](const py::object& x, const std::vector<std::string>& parameters, const py::object& controller,
         const py::object& case_, const py::object& motion, const std::vector<std::string>& outputs, int threads,
         const py::dict& params, std::uint64_t seed, const std::string& fidelity, double intensity,
         const std::string& tracking_signal, std::optional<double> plant_gain) {
        if (threads < 0) throw InputError("threads: expected 0 (all cores) or more, got " + std::to_string(threads));
        const auto engine =
            api::shared_engine(settings(controller, case_, motion, params, fidelity, intensity, tracking_signal, plant_gain));
        const auto out = api::parse_outputs(outputs);
        const bool python_controller = !py::isinstance<py::str>(controller) && !py::isinstance<py::dict>(controller);
        if (python_controller) threads = 1;  // one interpreter: one run at a time
        const auto matrix = matrix_of(x, parameters.size());
        const std::size_t rows = static_cast<std::size_t>(matrix.shape(0));
        std::vector<double> values(matrix.data(), matrix.data() + rows * parameters.size());
        auto cancel = std::make_shared<std::atomic<bool>>(false);
        std::vector<double> y = run_interruptible<std::vector<double>>(
            [=] { return engine->evaluate(values, rows, parameters, out, seed, threads, cancel.get()); },
            [cancel] { cancel->store(true); });
        py::array_t<double> result({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(out.size())});
        std::copy(y.begin(), y.end(), result.mutable_data());
        return result;
      },
      py::arg("X"), py::arg("parameters"), py::arg("controller"), py::arg("case") = py::int_(1),
      py::arg("motion") = "el-centro", py::arg("outputs") = std::vector<std::string>{"J2", "J4"}, py::arg("threads") = 0,
      py::arg("params") = py::dict(), py::arg("seed") = 1, py::arg("fidelity") = "exact", py::arg("intensity") = 0.4,
      py::arg("tracking_signal") = "measured", py::arg("plant_gain") = py::none());
}

/// rths.Study: a study file read and checked, and its run.
void bind_study(py::module_& m) {
  py::class_<PyStudy>(m, "Study", "A study, read and checked as rths run reads a study file.")
      .def_static("from_file", [](const std::filesystem::path& p) { return PyStudy{std::make_shared<Study>(Study::from_file(p))}; })
      .def_static("from_dict",
                  [](const py::dict& d, const std::filesystem::path& base_dir) {
                    const std::string text = toml::format(toml_of(d, ""));
                    try {
                      return PyStudy{std::make_shared<Study>(Study::from_text(text, "study dict", base_dir))};
                    } catch (const InputError& e) {
                      // "study dict:3: key 'samples': ..." names a line of a text the user never saw.
                      throw InputError("rths.Study(dict): " + without_generated_position(e.what(), "study dict"));
                    }
                  })
      .def_property_readonly("name", [](const PyStudy& s) { return s.study->name; })
      .def_property_readonly("text", [](const PyStudy& s) { return s.study->text; })
      .def_property_readonly("hash", [](const PyStudy& s) { return s.study->hash(); })
      .def_property_readonly("output", [](const PyStudy& s) { return s.study->output; })
      .def_property_readonly("num_runs", [](const PyStudy& s) {
        return s.study->num_samples() * s.study->controllers.size() * s.study->cases.size() * s.study->motions.size();
      })
      .def_property_readonly("warnings", [](const PyStudy& s) { return s.study->warnings; })
      .def_property_readonly("notes", [](const PyStudy& s) { return s.study->notes; })
      .def(
          "run",
          [](const PyStudy& s, int threads, bool progress, const std::optional<std::filesystem::path>& output,
             bool overwrite) {
            CampaignRunOptions o;
            o.threads = threads;
            o.progress = progress ? ProgressMode::kAuto : ProgressMode::kNone;
            if (output) o.output = *output;
            o.overwrite = overwrite;
            std::string why;
            if (!o.IsValid(&why)) throw InputError("run: " + why);
            auto study = s.study;
            const CampaignRunSummary summary = run_interruptible<CampaignRunSummary>(
                [study, o] {
                  const Campaign campaign(*study);
                  return run_campaign(campaign, o);
                },
                [] {});
            return run_summary(summary);
          },
          py::arg("threads") = 0, py::arg("progress") = true, py::arg("output") = py::none(), py::arg("overwrite") = false);
}

/// A study's analyses as the commands run them: one run replayed (rths simulate --study), the
/// linear stability of many plants (rths stability), the probability of failure (rths
/// reliability). The tables come back as `rths ... --format json` prints them.
void bind_study_analyses(py::module_& m) {
  m.def(
      "replay",
      [](const PyStudy& s, std::uint64_t sample, const std::string& controller, const std::string& case_label,
         const std::string& motion, bool history) {
        const RunReplayRequest request{.sample = sample, .controller = controller, .case_label = case_label,
                                       .motion = motion, .record_history = history, .name_prefix = ""};
        PyResult r;
        r.controller = controller;
        r.case_name = case_label;
        r.motion = motion;
        auto study = s.study;
        py::gil_scoped_release release;  // a controller written in Python takes the GIL per call
        const Campaign campaign(*study);
        const auto start = std::chrono::steady_clock::now();
        RunReplay replay = replay_run(campaign, request);
        r.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        r.plant = replay.plant;
        r.run = std::make_shared<const SimulationResult>(std::move(replay.result));
        return r;
      },
      py::arg("study"), py::arg("sample"), py::arg("controller"), py::arg("case"), py::arg("motion"), py::arg("history"));
  m.def(
      "stability_json",
      [](const PyStudy& s, std::uint64_t samples, int threads, std::optional<std::uint64_t> seed, bool delay_margin,
         const std::optional<std::filesystem::path>& output) {
        StabilityStudyOptions o;
        o.samples = samples;
        o.threads = threads;
        o.seed = seed;
        o.delay_margin = delay_margin;
        std::string why;
        if (!o.IsValid(&why)) throw InputError("stability: " + why);
        auto study = s.study;
        const std::filesystem::path path = output ? *output : default_stability_output(*study);
        const StabilityFile f = run_interruptible<StabilityFile>([study, o] { return run_stability_study(*study, o); }, [] {});
        if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
        f.write(path);
        return render(stability_file_tables(f), TableFormat::kJson);
      },
      py::arg("study"), py::arg("samples"), py::arg("threads"), py::arg("seed"), py::arg("delay_margin"),
      py::arg("output"));
  m.def(
      "reliability_json",
      [](const PyStudy& s, int threads, const std::optional<std::filesystem::path>& output, bool overwrite) {
        auto study = s.study;
        if (!study->reliability) {
          throw InputError("reliability: study '" + study->name + "' has no [reliability] table (docs/study-format.md, "
                           "\"Reliability\")");
        }
        ReliabilityOptions o;
        o.threads = threads;
        if (output) o.output = *output;
        o.overwrite = overwrite;
        std::string why;
        if (!o.IsValid(&why)) throw InputError("reliability: " + why);
        const ReliabilityFile f = run_interruptible<ReliabilityFile>([study, o] { return run_reliability(*study, o); }, [] {});
        return render(reliability_tables(f), TableFormat::kJson);
      },
      py::arg("study"), py::arg("threads"), py::arg("output"), py::arg("overwrite"));
}

/// Results files (export, summary), interruption, and the registries' lists.
void bind_files_and_lists(py::module_& m) {
  m.def("export_csv", [](const std::filesystem::path& p) { return export_csv(read_results_so_far(p)); },
        "Every run of a results file as `rths export` writes it (CSV, every double to the bit).");
  m.def(
      "summary_json",
      [](const std::filesystem::path& p, bool include_not_ok) {
        const ResultsFile results = read_results_so_far(p);
        return render(summary_tables(results, TableFormat::kJson, StatisticsRule{include_not_ok}), TableFormat::kJson);
      },
      py::arg("path"), py::arg("include_not_ok") = false);
  m.def("interrupt", [] { interruption::request(SIGINT); },
        "Asks the running evaluate() or Study.run() to stop, as Ctrl-C does (from any thread; Ctrl-C "
        "reaches only calls on the main thread). The call raises KeyboardInterrupt; a study stays "
        "resumable.");
  m.def("controllers", &controllers_list, "The registry's controller types with their parameter schemas.");
  m.def("parameters_json", [] { return plant_parameters_json(); }, "The plant parameters (`rths parameters --format json`).");
}

}  // namespace

PYBIND11_MODULE(_rths, m) {
  m.doc() = "The rths engine (see the rths package and docs/python.md).";
  m.attr("__version__") = std::string(kVersion);
  m.attr("numerics_version") = kNumericsVersion;
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  // Studies may name controllers written in Python (type = "python"): known from now on.
  if (!find_controller_type(kPythonControllerType)) register_controller_type(python::python_controller_type());
  // The cached engines may hold such controllers: they go while the interpreter still runs.
  py::module_::import("atexit").attr("register")(py::cpp_function([] { api::clear_engine_cache(); }));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  bind_result(m);
  bind_runs(m);
  bind_study(m);
  bind_study_analyses(m);
  bind_files_and_lists(m);
}
