// `rths simulate`: one virtual RTHS run, its J1–J9, and optionally its time histories.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/core.h>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "format_option.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/io/history_writer.hpp"
#include "rths/io/results_file.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/simulation/simulation.hpp"
#include "rths/stability/delay_tolerance.hpp"
#include "rths/stability/stability_margins.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/run_replay.hpp"

namespace rths::cli {

void print_study_messages(const Study& study) {
  for (const auto& w : study.warnings) fmt::print(stderr, "rths: warning: {}\n", w);
  for (const auto& n : study.notes) fmt::print(stderr, "rths: note: {}\n", n);
}

const CLI::Validator& finite_number() {
  static const CLI::Validator v(
      [](std::string& s) -> std::string {
        std::size_t used = 0;
        double x = 0.0;
        try {
          x = std::stod(s, &used);
        } catch (const std::exception&) {
          return "expected a number, got '" + s + "'";
        }
        if (used != s.size()) return "expected a number, got '" + s + "'";
        if (!std::isfinite(x)) return "expected a finite number, got '" + s + "'";
        return {};
      },
      "FINITE");
  return v;
}

namespace {

struct SimulateArgs {
  std::string controller;
  std::string case_name = "1";
  std::string motion = "el-centro";
  double intensity = 0.4;
  /// --a3, --beta1, --beta2, --ke, --me, ...: one flag per declared plant parameter.
  std::map<std::string, std::optional<double>> plant_values;
  std::map<std::string, std::optional<double>> plant_aliases;  ///< given with the parameter's own name (--zeta_e)
  std::optional<double> plant_gain, kalman_q;
  std::vector<std::string> params;
  std::string fidelity = "exact";
  std::string tracking = "measured";
  std::uint64_t seed = 1;
  bool no_noise = false;
  bool no_boundary_layer = false;
  std::optional<double> lambda, eta, kp, ki;
  std::string history;
  std::string format = "text";
  std::string study;
  std::uint64_t sample = 0;
  bool delay_tolerance = false;
  double max_delay_ms = DelayToleranceOptions{}.max_delay_ms;
};

void print_text(const SimulationResult& r, const RunMetadata& m) {
  fmt::print("controller {}  case {}  motion {} (intensity {})  fidelity {}  tracking {}\n",
             m.controller, m.case_name, m.motion, m.intensity, to_string(m.fidelity),
             to_string(m.tracking_signal));
  std::string plant;
  for (const auto& p : plant_parameter_schema()) {
    plant += fmt::format("{}{} = {} {}", plant.empty() ? "" : ", ", p.name, p.value_in(m.plant), p.unit);
  }
  fmt::print("plant: {}, gain = {}\n", plant, m.plant.command_gain);
  fmt::print("status: {}{}{}\n", to_string(r.status), r.message.empty() ? "" : ": ", r.message);
  fmt::print("force saturated: {}  (peak actuator force {:.1f} N)\n", r.force_saturated ? "yes" : "no",
             r.peak_force_N);
  fmt::print("{:>8}", "J1 ms");
  for (int j = 2; j <= kNumCriteria; ++j) fmt::print("{:>8}", fmt::format("J{} %", j));
  fmt::print("\n{:>8.1f}", r.criteria[0]);
  for (int j = 1; j < kNumCriteria; ++j) fmt::print("{:>8.2f}", r.criteria[j]);
  fmt::print("\n");
  fmt::print("stability (linearised loop, {}): stability_margin {:.4g} 1/s, delay_margin_ms {:.4g}\n",
             margin_basis_text(r.margin_basis), r.stability_margin_per_s, r.delay_margin_ms);
  if (!std::isnan(r.delay_tolerance_ms)) {
    fmt::print("delay_tolerance_ms {:.4g} (by simulation: the largest added command delay, whole ticks, with which "
               "the run finishes ok{})\n",
               r.delay_tolerance_ms,
               r.delay_tolerance_capped ? "; ok at the cap, so at least this" : r.delay_tolerance_ms < 0 ? "; the run is not ok without added delay" : "");
  }
}

/// A number for JSON: ±inf as "inf"/"-inf", NaN as null (JSON has neither).
nlohmann::ordered_json finite_or_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr;
}

void print_json(const SimulationResult& r, const RunMetadata& m) {
  nlohmann::ordered_json out;
  for (int j = 0; j < kNumCriteria; ++j) {
    const double v = r.criteria[j];
    out["J" + std::to_string(j + 1)] = std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr;
  }
  out["status"] = to_string(r.status);
  out["message"] = r.message;
  out["force_saturated"] = r.force_saturated;
  out["peak_force_N"] = r.peak_force_N;
  out["stop_time_s"] = r.stop_time_s;
  out["ticks"] = r.ticks;
  out["stability_margin"] = finite_or_text(r.stability_margin_per_s);
  out["delay_margin_ms"] = finite_or_text(r.delay_margin_ms);
  out["margin_basis"] = margin_basis_text(r.margin_basis);
  if (!std::isnan(r.delay_tolerance_ms)) {
    out["delay_tolerance_ms"] = r.delay_tolerance_ms;
    out["delay_tolerance_capped"] = r.delay_tolerance_capped;
  }
  out["controller"] = m.controller;
  out["case"] = m.case_name;
  out["motion"] = m.motion;
  out["intensity"] = m.intensity;
  out["fidelity"] = to_string(m.fidelity);
  out["tracking_signal"] = to_string(m.tracking_signal);
  out["seed"] = m.noise_key.seed;
  for (const auto& p : plant_parameter_schema()) out[p.name] = p.value_in(m.plant);
  out["plant_gain"] = m.plant.command_gain;
  fmt::print("{}\n", out.dump(2));
}

/// Writes the history file if asked, prints the result; the exit status of `rths simulate`.
int report_run(const SimulateArgs& a, const Scenario& scenario, const SimulationResult& result, const RunMetadata& meta) {
  if (!a.history.empty()) write_history_file(a.history, scenario, result, meta);
  if (format_of(a.format) == OutputFormat::kJson) {
    print_json(result, meta);
  } else {
    print_text(result, meta);
  }
  return result.finished() ? 0 : 3;
}

/// Replays one run of a study exactly as the campaign ran it.
int replay_study_run(const SimulateArgs& a) {
  // Everything but the labels comes from the study: refuse options that would be ignored.
  const bool plant_given = std::any_of(a.plant_values.begin(), a.plant_values.end(), [](const auto& v) { return v.second.has_value(); });
  if (a.delay_tolerance) {
    throw InputError("--delay-tolerance with --study: the study decides (its [stability] delay_tolerance); the "
                     "replay records the tolerance when the study does");
  }
  const bool overridden = plant_given || a.plant_gain || a.kalman_q || a.lambda || a.eta ||
                          a.kp || a.ki || !a.params.empty() || a.no_boundary_layer || a.no_noise ||
                          a.fidelity != "exact" || a.tracking != "measured" || a.intensity != 0.4 || a.seed != 1;
  if (overridden) {
    throw InputError("--study replays a run exactly as the study ran it: plant, controller, fidelity, tracking, "
                     "intensity and noise options cannot be combined with it (edit the study instead)");
  }
  Campaign campaign(Study::from_file(a.study));
  const Study& st = campaign.study();
  print_study_messages(st);
  const RunReplayRequest request{.sample = a.sample, .controller = a.controller, .case_label = a.case_name,
                                 .motion = a.motion, .record_history = !a.history.empty(), .name_prefix = "--"};
  const RunReplay replay = replay_run(campaign, request);
  const auto scenario_ptr = campaign.scenario(replay.key.case_index, replay.key.motion);
  const Scenario& scenario = *scenario_ptr;
  RunMetadata meta{st.controllers[replay.key.controller].label, scenario.structure.name, scenario.motion_name,
                   scenario.intensity, replay.options.fidelity, replay.options.tracking_signal, replay.options.noise_key,
                   replay.plant};
  const SimulationResult& result = replay.result;
  return report_run(a, scenario, result, meta);
}

/// A --param value as the parameter's declared kind wants it (number, integer, flag, text or
/// path); for plug-ins, which declare none, a number when it reads as one, true/false as a flag,
/// otherwise text.
ControllerParameters::Value parse_param_value(const ParameterInfo* info, const std::string& name,
                                              const std::string& value) {
  auto number = [&](bool whole) -> std::optional<ControllerParameters::Value> {
    try {
      std::size_t used = 0;
      if (whole) {
        const long long x = std::stoll(value, &used);
        if (used == value.size()) return x;
      } else {
        const double x = std::stod(value, &used);
        if (used == value.size()) return x;
      }
    } catch (const std::exception&) {
    }
    return std::nullopt;
  };
  const ParameterKind kind = info ? info->kind : ParameterKind::kString;
  if (info && kind != ParameterKind::kString && kind != ParameterKind::kPath) {
    std::optional<ControllerParameters::Value> v;
    if (kind == ParameterKind::kFlag && (value == "true" || value == "false")) v = value == "true";
    if (kind == ParameterKind::kNumber) v = number(false);
    if (kind == ParameterKind::kInteger) v = number(true);
    if (!v) {
      throw InputError("--param " + name + "=" + value + ": expected " +
                       (kind == ParameterKind::kFlag ? std::string("true or false") : "a " + std::string(to_string(kind))));
    }
    return *v;
  }
  if (info) return value;
  if (value == "true" || value == "false") return value == "true";
  if (auto v = number(false)) return *v;
  return value;
}

/// The controller the options describe: a registered type or a plug-in, with its parameters.
/// The shorthands --kp, --ki, --lambda, --eta, --kalman-q and --no-boundary-layer are
/// --param kp=..., ki=..., lambda=..., eta=..., kalman_q=... and boundary_layer=false.
ControllerSpec controller_spec(const SimulateArgs& a) {
  ControllerSpec spec;
  const bool is_plugin = a.controller.find(".so") != std::string::npos || a.controller.find('/') != std::string::npos;
  if (is_plugin) spec.plugin = a.controller;
  else spec.type = a.controller;
  const ControllerType* type = is_plugin ? nullptr : find_controller_type(a.controller);
  for (const auto& p : type ? type->parameters.parameters() : std::vector<ParameterInfo>{}) {
    if (p.kind != ParameterKind::kBlocks) continue;
    throw InputError("--controller '" + a.controller + "': its diagram ([[controllers.LABEL." + p.name +
                     "]] tables) is described in a study file; replay one of its runs with --study STUDY.toml "
                     "--controller LABEL");
  }
  if (!is_plugin && !type) {
    throw InputError("--controller '" + a.controller + "': expected " + controller_type_list() +
                     " or a plug-in shared library (path/to/libname.so)");
  }
  spec.parameters = ControllerParameters("controller '" + a.controller + "'");
  if (a.kp) spec.parameters.set("kp", *a.kp, "--kp");
  if (a.ki) spec.parameters.set("ki", *a.ki, "--ki");
  if (a.kalman_q) spec.parameters.set("kalman_q", *a.kalman_q, "--kalman-q");
  if (a.no_boundary_layer) spec.parameters.set("boundary_layer", false, "--no-boundary-layer");
  if (a.lambda) spec.parameters.set("lambda", *a.lambda, "--lambda");
  if (a.eta) spec.parameters.set("eta", *a.eta, "--eta");
  for (const auto& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--param '" + kv + "': expected NAME=VALUE");
    const std::string name = kv.substr(0, eq), value = kv.substr(eq + 1);
    const ParameterInfo* info = type ? type->parameters.find(name) : nullptr;
    spec.parameters.set(name, parse_param_value(info, name, value), "--param " + name);
  }
  return spec;
}

int run_simulate(const SimulateArgs& a) {
  if (!a.study.empty()) return replay_study_run(a);
  const auto fidelity = parse_fidelity(a.fidelity);
  if (!fidelity) throw InputError("--fidelity '" + a.fidelity + "': expected exact or simulink");
  const auto tracking = parse_tracking_signal(a.tracking);
  if (!tracking) throw InputError("--tracking-signal '" + a.tracking + "': expected measured or estimate");

  PlantParameters plant;
  std::string why;
  for (const auto& p : plant_parameter_schema()) {
    const auto it = a.plant_values.find(p.name);
    if (it == a.plant_values.end() || !it->second) continue;
    if (!p.IsValidValue(*it->second, &why)) throw InputError("--" + p.name + ": " + why);
    p.set_in(plant, *it->second);
  }
  if (a.plant_gain) plant.command_gain = *a.plant_gain;
  if (!plant.IsValid(&why)) throw InputError(why);

  const ControllerSpec spec = controller_spec(a);
  const ControllerContext context{};
  const auto controller = make_controller(spec, context);

  const GroundMotion motion = GroundMotion::from_name_or_file(a.motion);
  for (const auto& note : motion.notes()) fmt::print(stderr, "rths: note: {}\n", note);
  const Scenario scenario = Scenario::make(StructureCase::from_name_or_file(a.case_name), motion, a.intensity);
  SimulationOptions options;
  options.fidelity = *fidelity;
  options.tracking_signal = *tracking;
  options.noise.enabled = !a.no_noise;
  options.noise_key = {a.seed, 0};
  options.record_history = !a.history.empty();
  SimulationResult result = simulate(scenario, plant, *controller, options);
  record_stability_margins(scenario.structure, scenario.dt_s, plant, *controller, options.fidelity, result);
  if (a.delay_tolerance) {
    DelayToleranceOptions tolerance;
    tolerance.max_delay_ms = a.max_delay_ms;
    if (!tolerance.IsValid(&why)) throw InputError("--max-delay-ms: " + why);
    record_delay_tolerances(std::span<SimulationResult>(&result, 1), std::span<const PlantParameters>(&plant, 1),
                            std::span<const SimulationOptions>(&options, 1), scenario, *controller, tolerance);
  }

  RunMetadata meta{controller->name(), scenario.structure.name, scenario.motion_name, a.intensity,
                   *fidelity, *tracking, options.noise_key, plant};
  return report_run(a, scenario, result, meta);
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Run one virtual RTHS simulation and print " + criteria_span_text() + " (" + criteria_units_text() + ").\n"
      "Exit status: 0 finished, 3 the run diverged or failed, 2 bad input.");
  sub->add_option("--controller", args->controller,
                  "Controller: " + controller_type_list() +
                      " (`rths controllers` lists their parameters), or a plug-in shared library "
                      "(path/to/libname.so); with --study: a controller label of the study")
      ->required();
  sub->add_option("--case", args->case_name,
                  "Partitioning case 1-4, or a JSON case file (mass_kg, stiffness_N_per_m, "
                  "modal_damping_ratios)")->capture_default_str();
  sub->add_option("--motion", args->motion,
                  "Ground motion: el-centro, kobe, morgan-hill, chirp, or a file (.csv/.txt "
                  "two columns time s, accel m/s^2; .AT2 PEER NGA in g; .mat 2xN)")->capture_default_str();
  sub->add_option("--intensity", args->intensity, "Scale factor on the record (dimensionless)")
      ->capture_default_str()->check(finite_number());
  // Plant parameters, `rths parameters` lists them: spelled with hyphens as every other option
  // (--zeta-e, --command-delay-ms); the parameter's own name (--zeta_e) is accepted too, unlisted.
  for (const auto& p : plant_parameter_schema()) {
    std::string hyphens = p.name;
    std::replace(hyphens.begin(), hyphens.end(), '_', '-');
    sub->add_option("--" + hyphens, args->plant_values[p.name],
                    fmt::format("Plant: {} {}, {} (nominal {})", p.description, p.symbol, p.unit, p.nominal))
        ->check(finite_number());
    if (hyphens != p.name) {
      sub->add_option("--" + p.name, args->plant_aliases[p.name], "the same as --" + hyphens)
          ->check(finite_number())
          ->group("");  // hidden from --help
    }
  }
  sub->add_option("--plant-gain", args->plant_gain, "Command gain of the plant (nominal 1.0261)")
      ->check(finite_number());
  sub->add_option("--fidelity", args->fidelity,
                  "a2*x' term: exact (velocity state) or simulink (the reference model's Derivative "
                  "block; needed for published numbers)")
      ->capture_default_str()->check(CLI::IsMember({"exact", "simulink"}));
  sub->add_option("--tracking-signal", args->tracking,
                  "Signal J1-J5 use: measured (x_m) or estimate (the controller's, e.g. SMC's x_hat1)")
      ->capture_default_str()->check(CLI::IsMember({"measured", "estimate"}));
  sub->add_option("--seed", args->seed, "Sensor-noise seed (non-negative integer)")->capture_default_str();
  sub->add_flag("--no-noise", args->no_noise, "Turn the sensor noise off");
  sub->add_flag("--delay-tolerance", args->delay_tolerance,
                "Also find delay_tolerance_ms: the largest added command delay (whole ticks) with which this run "
                "still finishes ok, by bisection (about 8 more runs; docs/model.md section 13)");
  sub->add_option("--max-delay-ms", args->max_delay_ms, "With --delay-tolerance: the search's cap, ms (0 < cap <= 500)")
      ->capture_default_str()->check(finite_number());
  sub->add_option("--param", args->params,
                  "NAME=VALUE: a controller parameter (repeatable), e.g. --param kp=2.5; `rths controllers` "
                  "lists each type's parameters with units, defaults and ranges")
      ->take_all();
  // Shorthands kept for scripts written against rths 0.1.
  sub->add_option("--kp", args->kp, "= --param kp=VALUE")->check(finite_number())->group("Shorthands");
  sub->add_option("--ki", args->ki, "= --param ki=VALUE")->check(finite_number())->group("Shorthands");
  sub->add_option("--kalman-q", args->kalman_q, "= --param kalman_q=VALUE")->check(finite_number())
      ->group("Shorthands");
  sub->add_flag("--no-boundary-layer", args->no_boundary_layer, "= --param boundary_layer=false")
      ->group("Shorthands");
  sub->add_option("--lambda", args->lambda, "= --param lambda=VALUE")->check(finite_number())->group("Shorthands");
  sub->add_option("--eta", args->eta, "= --param eta=VALUE")->check(finite_number())->group("Shorthands");
  sub->add_option("--history", args->history,
                  "Write the time histories to this HDF5 file (t, x1-x3 and reference, x_m, f_m, "
                  "y_gc, controller signals)");
  sub->add_option("--study", args->study,
                  "Replay one run of this study exactly (--controller, --case and --motion are then the "
                  "study's labels; plant, noise and settings come from the study)")
      ->check(CLI::ExistingFile);
  sub->add_option("--sample", args->sample, "With --study: the sample index (0 = nominal when the study has one)")
      ->capture_default_str();
  add_format_option(sub, args->format, {OutputFormat::kText, OutputFormat::kJson});
  return [args] {
    for (const auto& [name, value] : args->plant_aliases) {  // --zeta_e for --zeta-e
      if (!value) continue;
      std::string hyphens = name;
      std::replace(hyphens.begin(), hyphens.end(), '_', '-');
      if (args->plant_values[name]) throw InputError("--" + hyphens + " and --" + name + " are one option: give it once");
      args->plant_values[name] = value;
    }
    return run_simulate(*args);
  };
}

}  // namespace rths::cli
