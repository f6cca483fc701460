#include "rths/tune/best_study.hpp"

#include <algorithm>
#include <cstring>
#include <fmt/core.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rths/control/controller_registry.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/tune/tuner.hpp"
#include "util/toml_line_scanner.hpp"
#include "util/toml_text.hpp"

namespace rths {
namespace {

/// The name of a table header line's first key ("[tune.parameters.kp]" → "tune").
std::string header_table_name(const std::string& line, std::size_t first) {
  std::string name = line.substr(first);
  name.erase(0, name.find_first_not_of("[ \t"));
  return name.substr(0, name.find_first_of(".] \t"));
}

/// True for a top-level `output = ...` line.
bool is_output_key(const std::string& line, std::size_t first) {
  if (line.compare(first, 6, "output") != 0) return false;
  const auto next = line.find_first_not_of(" \t", first + 6);
  return next != std::string::npos && line[next] == '=';
}

/// A parameter's value as TOML (paths absolute, so that the best study reads from anywhere).
std::string toml_parameter_value(const ControllerParameters::Value* v, const ParameterInfo* info) {
  if (const auto* d = std::get_if<double>(v)) return toml_double(*d);
  if (const auto* i = std::get_if<long long>(v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(v)) return *b ? "true" : "false";
  if (const auto* str = std::get_if<std::string>(v)) {
    return toml_string(info && info->kind == ParameterKind::kPath ? std::filesystem::absolute(*str).string() : *str);
  }
  return "";
}

/// Step 2: the tuned entry's table, with a comment saying where it came from.
std::string tuned_entry_text(const Study& study, const TuneFile& tuning) {
  const TuneSpec& t = *study.tune;
  const ControllerEntry& entry = study.controllers.at(t.controller_index);
  const TuneEvaluation& best = tuning.best_evaluation();
  const ControllerSpec spec = tuned_spec(study, best.parameters);
  std::string text = fmt::format(
      "\n# Added by rths tune (rths {}, {}): '{}' tuned for {} over {} plants x {} cases x {} motions;\n"
      "# evaluation {} of {} ({}), objective {}{}.\n",
      tuning.rths_version, tuning.created_utc, entry.label, tuning.objective, tuning.samples, tuning.cases.size(),
      tuning.motions.size(), best.index, tuning.evaluations.size(), tuning.algorithm, toml_double(best.objective),
      best.feasible ? "" : " (INFEASIBLE: some runs were not ok)");
  text += "[controllers." + toml_string(tuned_label(entry.label)) + "]\n";
  if (!spec.plugin.empty()) {
    text += "plugin = " + toml_string(std::filesystem::absolute(spec.plugin).string()) + "\n";
    if (spec.type != "plugin") text += "type = " + toml_string(spec.type) + "\n";
  } else {
    text += "type = " + toml_string(spec.type) + "\n";
  }
  if (entry.plant_gain) text += "plant_gain = " + toml_double(*entry.plant_gain) + "\n";
  if (entry.fidelity) text += "fidelity = " + toml_string(std::string(to_string(*entry.fidelity))) + "\n";
  if (entry.tracking_signal) {
    text += "tracking_signal = " + toml_string(std::string(to_string(*entry.tracking_signal))) + "\n";
  }
  const ControllerType* type = spec.plugin.empty() ? find_controller_type(spec.type) : nullptr;
  for (const auto& name : spec.parameters.names()) {
    const ParameterInfo* info = type ? type->parameters.find(name) : nullptr;
    text += toml_key(name) + " = " + toml_parameter_value(spec.parameters.value(name), info) + "\n";
  }
  return text;
}

/// Step 3: reads `text` back as rths run will; the tuned entry must carry the best parameters'
/// exact bits.
void check_best_study(const Study& study, const TuneFile& tuning, const std::string& text,
                      const std::filesystem::path& output) {
  const TuneSpec& t = *study.tune;
  const ControllerEntry& entry = study.controllers.at(t.controller_index);
  const TuneEvaluation& best = tuning.best_evaluation();
  const Study check = Study::from_text(text, output.string() + " (best study)", study.path.parent_path());
  const auto it = std::find_if(check.controllers.begin(), check.controllers.end(),
                               [&](const ControllerEntry& e) { return e.label == tuned_label(entry.label); });
  bool same = !check.tune && it != check.controllers.end();
  for (std::size_t i = 0; same && i < t.parameters.size(); ++i) {
    const auto* v = it->spec.parameters.value(t.parameters[i].name);
    const auto* d = v ? std::get_if<double>(v) : nullptr;
    same = d && std::memcmp(d, &best.parameters[i], sizeof(double)) == 0;
  }
  if (!same) throw std::runtime_error("rths tune: the best study's text does not read back to the tuned parameters");
}

}  // namespace

std::string study_text_without_tune(const std::string& study_text, const std::string& output_line) {
  std::vector<std::string> kept;
  bool in_tune = false, seen_header = false, output_set = false;
  TomlLineScanner scanner;
  std::istringstream in(study_text);
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t");
    const bool top = scanner.at_top_level();
    const bool header = top && first != std::string::npos && line[first] == '[';
    scanner.feed(line);
    if (header) {
      scanner.reset_depth();
      if (!seen_header && !output_set) kept.push_back(output_line);
      seen_header = output_set = true;
      const std::string name = header_table_name(line, first);
      in_tune = name == "tune" || name == "\"tune\"";
    }
    if (in_tune) continue;
    if (top && !seen_header && first != std::string::npos && is_output_key(line, first)) {
      kept.push_back(output_line);
      output_set = true;
      continue;  // a one-line value: `output` is a string
    }
    kept.push_back(line);
  }
  if (!output_set) kept.insert(kept.begin(), output_line);
  while (!kept.empty() && kept.back().find_first_not_of(" \t\r") == std::string::npos) kept.pop_back();
  std::string text;
  for (const auto& line : kept) text += line + "\n";
  return text;
}

std::string best_study_text(const Study& study, const TuneFile& tuning, const std::filesystem::path& output) {
  if (!study.tune) throw std::logic_error("best_study_text: the study has no [tune]");
  require_numerics_version(tuning.numerics_version, tuning.rths_version, "the tuning of study '" + study.name + "'",
                           "this rths would not reproduce its best evaluation; tune again (--overwrite), or write "
                           "the best study with the rths that tuned");
  const std::string output_line = "output = " + toml_string(output.string()) + "  # set by rths tune";
  const std::string text = study_text_without_tune(study.text, output_line) + tuned_entry_text(study, tuning);
  check_best_study(study, tuning, text, output);
  return text;
}

}  // namespace rths
