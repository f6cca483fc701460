// Room study/ (study.hpp, distribution.hpp, sampler.hpp, objective.hpp): what a study is — its
// file, read and checked, the plant parameters' distributions and the sampling designs — before
// anything runs. Below it: model, plant, control, simulation, io and stats; above it: campaign,
// tune and the command line.
//
// A robustness study as read from its TOML file (docs/study-format.md): which controllers,
// cases and motions, how many perturbed plants and how they are drawn.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/plant/plant_parameters.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/stability/delay_tolerance.hpp"
#include "rths/study/design_file.hpp"
#include "rths/study/distribution.hpp"
#include "rths/study/failure_event.hpp"
#include "rths/study/objective.hpp"
#include "rths/study/tune_constraint.hpp"
#include "rths/study/sampler.hpp"
#include "rths/reliability/reliability_spec.hpp"
#include "rths/tune/tune_spec.hpp"

namespace rths {

/// One uncertain plant parameter of a study (declared in rths/plant/plant_parameter_schema.hpp).
/// Every study has the benchmark's four, in this order: a3 (1/s), beta1 (1/s), beta2 (1/s^2),
/// ke (N/m), by default with the benchmark's normal distributions; then the optional ones the
/// study gives a distribution (me, zeta_e, a2, a1beta0), in the schema's order.
struct ParameterSpec {
  std::string name;  ///< a plant parameter's name ("a3", ..., "me")
  std::string unit;  ///< its unit ("1/s", ...)
  Distribution distribution;
};

/// A [controllers.LABEL] entry: a controller with its settings, and per-entry overrides.
struct ControllerEntry {
  std::string label;  ///< as in the study; letters, digits, '-', '_', '.', '+'
  std::string where;  ///< "FILE:LINE" of its table, for messages
  std::string tracking_where;  ///< "FILE:LINE" of its tracking_signal, if it has one
  ControllerSpec spec;
  /// Built once when the study is read (plug-ins loaded then); shared by every run, on every
  /// thread (Controller methods are const).
  std::shared_ptr<const Controller> controller;
  std::optional<double> plant_gain;              ///< overrides the plant's command gain
  std::optional<Fidelity> fidelity;              ///< overrides the study's fidelity
  std::optional<TrackingSignal> tracking_signal; ///< overrides the study's tracking signal
};

struct CaseEntry {
  std::string label;   ///< "1".."4" or the case file's stem
  std::string source;  ///< "1".."4" or the file path (resolved against the study's folder)
};

struct MotionEntry {
  std::string label;   ///< benchmark name or the file's stem
  std::string source;  ///< benchmark name or the file path (resolved against the study's folder)
  double intensity = 0.4;
  /// A motion file as the reader read it (with the bytes the study's identity hashes); the
  /// campaign runs this record instead of reading the file again. Null for benchmark names.
  std::shared_ptr<const GroundMotion> record;
};

struct HistoryPolicy {
  enum class Keep { kNone, kNominal, kWorst };
  Keep keep = Keep::kNone;
  int count = 1;      ///< kWorst: how many samples per (controller, case, motion)
  int criterion = 1;  ///< kWorst: index of J (0 = J1 … 8 = J9) ranking the samples, higher = worse
  /// At most this many histories in all (each costs about 10 doubles per tick on disk).
  std::size_t max_total = 64;
};

/// [stability]: what every run records beside its stability margins (docs/study-format.md).
struct StabilitySpec {
  /// delay_tolerance: each run's delay_tolerance_ms by simulation (up to 1 + log2 of the cap's
  /// ticks more simulations a run: 8 for the default cap).
  bool delay_tolerance = false;
  DelayToleranceOptions tolerance;  ///< max_delay_ms, the search's cap
};

struct Study {
  std::filesystem::path path;  ///< the file it was read from (empty for text)
  std::string text;            ///< the file's exact text (stored in results; hashed)
  std::string name;
  std::uint64_t seed = 1;
  std::uint64_t perturbed_samples = 0;  ///< key `samples` (saltelli: samples · (d + 2))
  std::uint64_t saltelli_base = 0;      ///< saltelli: the base size N (key `samples`)
  bool nominal_sample = true;           ///< sample 0 is the nominal plant
  SamplingMethod method = SamplingMethod::kMonteCarlo;
  /// method = "file": the design file (resolved against the study's folder) and its plants,
  /// sample i = row i (after the nominal sample when nominal_sample = true).
  std::filesystem::path design;
  DesignFile design_plants;
  std::vector<ParameterSpec> parameters;
  std::vector<ControllerEntry> controllers;
  std::vector<CaseEntry> cases;
  std::vector<MotionEntry> motions;
  Fidelity fidelity = Fidelity::kExact;
  TrackingSignal tracking_signal = TrackingSignal::kMeasured;
  std::filesystem::path output;  ///< results file (relative to the working directory)
  HistoryPolicy histories;
  StabilitySpec stability;       ///< [stability]
  std::optional<TuneSpec> tune;  ///< [tune], read by `rths tune` (`rths run` ignores it)
  /// [reliability], read by `rths reliability` (`rths run` and `rths tune` ignore it).
  std::optional<ReliabilitySpec> reliability;
  /// See hash(); set by the reader (empty: the hash of `text` alone).
  std::string identity_hash;
  /// What the reader noticed but accepted, "FILE:LINE: ..." each (e.g. a blocks controller with
  /// unstable poles); the commands print them on stderr.
  std::vector<std::string> warnings;
  /// What the reader passed over and says once, "FILE:LINE: ..." each (a motion file's header
  /// line): the commands print them on stderr; unlike warnings, results files do not keep them.
  std::vector<std::string> notes;

  std::uint64_t num_samples() const { return perturbed_samples + (nominal_sample ? 1 : 0); }
  /// Names of the parameters that vary (the design's dimensions, in order).
  std::vector<std::string> varying_parameters() const;
  /// The study's identity, 16 hex digits: FNV-1a 64 of the text and of every file it names
  /// (case and motion files, plug-ins, controller `path` parameters). Any edit of the text or
  /// of those files makes a different study; a study that names no files hashes its text alone.
  std::string hash() const;
  /// The files the study names whose content decides its results (case and motion files,
  /// plug-ins, controller `path` parameters), resolved against its folder.
  std::vector<std::filesystem::path> named_files() const;

  /// Parses and validates. Throws InputError "FILE:LINE: key 'K': what was expected".
  static Study from_file(const std::filesystem::path& path);
  static Study from_text(const std::string& text, const std::string& source_name,
                         const std::filesystem::path& base_dir = {});
};

}  // namespace rths
