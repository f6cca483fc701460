// Room api/ (engine.hpp): the engine as the Python module and the MATLAB/Octave gateway call it —
// one controller on one case and motion, ready to run any plant — so that both bindings only
// translate types, and every run they make is the run `rths simulate` and `rths run` make.
//
// An Engine is a study of one controller entry, one case and one motion, read by the study
// reader (the same checks and messages as a study file), and its campaign. simulate() runs one
// plant with the sensor noise of `rths simulate --seed S` (noise key (S, 0)); evaluate() runs
// many plants with that same noise, in parallel and through the batched kernel, each row equal
// bit for bit to simulate() of its plant. shared_engine() keeps the last few engines, so that
// repeated calls do not prepare the same scenario (the reference response) again.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/run_quantity.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {
class Campaign;
}

namespace rths::api {

/// The controller of a run, as a binding names it: a registered type or a plug-in with its
/// parameters, or an entry of a study file (with that entry's settings).
struct ControllerChoice {
  std::string type;                    ///< "pi-p", "smc", ... (`rths controllers`)
  std::filesystem::path plugin;        ///< a plug-in shared library, instead of type
  std::filesystem::path study;         ///< a study file ...
  std::string label;                   ///< ... and the label of its [controllers.LABEL] entry
  /// Parameters of the type or plug-in, checked by the study reader (names, kinds, ranges).
  std::vector<std::pair<std::string, ControllerParameters::Value>> parameters;
  /// A controller object built by the binding (a controller written in Python), instead of all
  /// of the above; run one plant at a time (it has no batched form).
  std::shared_ptr<const Controller> object;
};

struct RunSettings {
  ControllerChoice controller;
  std::string case_name = "1";         ///< "1".."4" or a case file (JSON)
  std::string motion = "el-centro";    ///< a benchmark motion or a motion file
  double intensity = 0.4;              ///< scale factor on the record (dimensionless)
  std::string fidelity = "exact";      ///< "exact" or "simulink" (docs/model.md §8)
  std::string tracking_signal = "measured";  ///< "measured" or "estimate"
  std::optional<double> plant_gain;    ///< the plant's command gain (nominal 1.0261)
};

/// What evaluate() returns per plant: a run quantity (J1..J9, force_margin, command_margin,
/// stability_margin, delay_margin_ms, delay_tolerance_ms: searched only when asked for) or
/// "status" (0 ok, 1 force limit, 2 diverged, 3 error).
struct Output {
  std::optional<RunQuantity> quantity;  ///< empty: the status code
  std::string name;
};
/// Parses output names; InputError naming the one not known and listing the known.
std::vector<Output> parse_outputs(const std::vector<std::string>& names);

/// A file an engine read (a study file, a motion or case file, a plug-in, a blocks .mat file, a
/// Python controller's script), and the hash of its bytes when the engine was built.
struct InputFile {
  std::filesystem::path path;  ///< absolute
  std::uint64_t hash = 0;      ///< stable_hash of the bytes; 0 when the file could not be read
};

class Engine {
 public:
  /// Reads the settings as a study; InputError with the reader's message for bad input.
  explicit Engine(const RunSettings& settings);
  ~Engine();
  Engine(Engine&&) noexcept;

  /// The nominal plant with `values` set (plant parameter names, `rths parameters`); InputError
  /// naming an unknown name or a value outside its physical range.
  PlantParameters plant(std::span<const std::pair<std::string, double>> values) const;
  /// One run with the sensor noise of seed `seed` (`rths simulate --seed`), histories when
  /// asked, its delay_tolerance_ms when `delay_tolerance` (`rths simulate --delay-tolerance`,
  /// the default cap). Never throws for numerical trouble (a status says it).
  SimulationResult simulate(const PlantParameters& plant, std::uint64_t seed, bool history,
                            bool delay_tolerance = false) const;
  /// Runs the `rows` plants of x (rows × parameters.size(), row-major; each row the values of
  /// `parameters` on top of the nominal plant) and returns rows × outputs.size() values,
  /// row-major (NaN where a run has no such value). A plant outside a parameter's physical
  /// range gives an error row, not an exception. Runs on `threads` threads (0: all cores);
  /// when `cancel` becomes true or an interruption is requested (util/interruption.hpp), plants
  /// not yet started are skipped and evaluate() throws Cancelled.
  std::vector<double> evaluate(std::span<const double> x, std::size_t rows, const std::vector<std::string>& parameters,
                               const std::vector<Output>& outputs, std::uint64_t seed, int threads,
                               const std::atomic<bool>* cancel = nullptr) const;
  /// The controller's label (the type, the plug-in's file stem, or the study entry's label).
  const std::string& controller_label() const;
  /// The study text the settings were read as (for messages and tests).
  const std::string& study_text() const;
  /// Every file the engine's study read, hashed when the engine was built.
  const std::vector<InputFile>& input_files() const;
  /// True when each input file still has the bytes it had then (each is read and hashed).
  bool inputs_unchanged() const;

  struct Cancelled : std::exception {
    const char* what() const noexcept override { return "cancelled"; }
  };

 private:
  std::unique_ptr<Campaign> campaign_;
  std::optional<double> plant_gain_;
  std::string label_, text_;
  std::vector<InputFile> inputs_;
};

/// An Engine for `settings` from a cache of the last 16, keyed by the settings and the working
/// folder (relative paths resolve against it); a cached engine is used only while every file
/// it read has the bytes it had (Engine::inputs_unchanged, checked on every call), else it is
/// built anew. Thread-safe. A controller object is not cached: each call builds its engine.
std::shared_ptr<const Engine> shared_engine(const RunSettings& settings);

/// Empties shared_engine's cache (the Python module does at interpreter exit, while the
/// controllers written in Python that cached engines hold can still be destroyed).
void clear_engine_cache();

/// The value of one output in a run.
double output_value(const Output& output, const RunRecord& run);

}  // namespace rths::api
