#include "rths/api/engine.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <limits>
#include <list>
#include <mutex>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "rths/campaign/campaign.hpp"
#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/study/study.hpp"
#include "util/file_hash.hpp"
#include "util/interruption.hpp"
#include "util/test_hooks.hpp"
#include "util/toml_text.hpp"
#include "util/available_cpus.hpp"

namespace rths::api {
namespace {

constexpr std::uint32_t kOnly = 0;  // the study's one controller, case and motion

std::string toml_value(const ControllerParameters::Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return toml_double(*d);
  if (const auto* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return toml_string(std::get<std::string>(v));
}

/// A case number as an integer (the reader checks it is 1..4), anything else as a case file.
std::string case_value(const std::string& c) {
  const bool number = !c.empty() && c.size() < 10 && std::all_of(c.begin(), c.end(), [](char d) { return d >= '0' && d <= '9'; });
  return number ? c : toml_string(c);
}

/// The study the settings describe (a type or plug-in entry; a study file's entry is copied in
/// after reading).
std::string settings_as_study(const RunSettings& s, const std::string& label) {
  std::string text = fmt::format(
      "name = \"api\"\nsamples = 0\ncases = [{}]\nmotions = [{}]\nintensity = {}\nfidelity = {}\n"
      "tracking_signal = {}\noutput = \"api.h5\"\n[controllers.{}]\n",
      case_value(s.case_name), toml_string(s.motion), toml_double(s.intensity), toml_string(s.fidelity),
      toml_string(s.tracking_signal), toml_key(label));
  const ControllerChoice& c = s.controller;
  if (!c.study.empty() || c.object) return text + "type = \"pi-p\"  # replaced by the chosen controller\n";
  if (!c.plugin.empty()) text += "plugin = " + toml_string(std::filesystem::absolute(c.plugin).string()) + "\n";
  else text += "type = " + toml_string(c.type) + "\n";
  for (const auto& [name, value] : c.parameters) text += toml_key(name) + " = " + toml_value(value) + "\n";
  return text;
}

std::string choice_label(const ControllerChoice& c) {
  if (c.object) {
    if (!c.type.empty() || !c.plugin.empty() || !c.study.empty() || !c.parameters.empty()) {
      throw InputError("controller: an object takes no type, plug-in, study or parameters");
    }
    return c.object->name();
  }
  const int given = (c.type.empty() ? 0 : 1) + (c.plugin.empty() ? 0 : 1) + (c.study.empty() ? 0 : 1);
  if (given != 1) {
    throw InputError("controller: give exactly one of a type (\"pi-p\", \"smc\", ...), a plug-in (\"plugin\": "
                     "\"lib.so\") or a study file's entry (\"study\": \"s.toml\", \"label\": \"PI-P\")");
  }
  if (!c.study.empty()) {
    if (c.label.empty()) throw InputError("controller: a study file's entry needs its label (\"label\": \"...\")");
    if (!c.parameters.empty()) {
      throw InputError("controller: a study file's entry takes its parameters from the study; edit the study instead");
    }
    return c.label;
  }
  return c.plugin.empty() ? c.type : c.plugin.stem().string();
}

/// A study reader's message about the settings' study, in the caller's terms: its keys become
/// the arguments that set them ("key 'controllers.smcc.type': ..." → "controller: ...").
std::string as_argument_message(std::string message) {
  static const std::vector<std::pair<std::string, std::string>> keys = {
      {"cases", "case"}, {"motions", "motion"}, {"intensity", "intensity"}, {"fidelity", "fidelity"},
      {"tracking_signal", "tracking_signal"}};
  const std::string prefix = "key '";
  if (message.rfind(prefix, 0) == 0) {
    const auto end = message.find("': ", prefix.size());
    if (end != std::string::npos) {
      const std::string key = message.substr(prefix.size(), end - prefix.size());
      std::string argument;
      for (const auto& [k, a] : keys) {
        if (key == k) argument = a;
      }
      if (key.rfind("controllers.", 0) == 0) {
        const auto dot = key.rfind('.');
        const std::string leaf = key.substr(dot + 1);
        argument = leaf == "type" || leaf == "plugin" ? "controller" : "controller parameter '" + leaf + "'";
      }
      if (!argument.empty()) message = argument + ": " + message.substr(end + 3);
    }
  }
  const std::string toml_hint = "plugin = \"path/to/plugin.so\"";
  if (const auto at = message.find(toml_hint); at != std::string::npos) {
    message.replace(at, toml_hint.size(), "{\"plugin\": \"path/to/plugin.so\"}");
  }
  return message;
}

/// The settings' study, read by the study reader; its messages lose the position in a text the
/// user never wrote ("rths settings:12: key 'controllers.smc.lamda': ..." → "key ...").
Study read_settings(const std::string& text) {
  constexpr const char* kSource = "rths settings";
  try {
    return Study::from_text(text, kSource, std::filesystem::current_path());
  } catch (const InputError& e) {
    std::string message = e.what();
    const std::string quoted = "study file '" + std::string(kSource) + "': ";
    if (message.rfind(quoted, 0) == 0) message = message.substr(quoted.size());
    if (message.rfind(kSource, 0) == 0) {
      const auto colon = message.find(": ", std::string(kSource).size());
      if (colon != std::string::npos) message = message.substr(colon + 2);
    }
    throw InputError(as_argument_message(message));
  }
}

/// The files a study read: its own file (when it has one) and those it names.
void add_inputs(const Study& study, std::vector<InputFile>& inputs) {
  std::vector<std::filesystem::path> files = study.named_files();
  if (!study.path.empty()) files.push_back(study.path);
  for (const auto& f : files) {
    const auto path = std::filesystem::absolute(f);
    const bool known = std::any_of(inputs.begin(), inputs.end(), [&](const InputFile& i) { return i.path == path; });
    if (!known) inputs.push_back({path, file_content_hash(path)});
  }
}

/// The cache: most recent first, at most kCapacity engines.
struct EngineCache {
  static constexpr std::size_t kCapacity = 16;
  std::mutex mutex;
  std::list<std::pair<std::string, std::shared_ptr<const Engine>>> entries;
};

EngineCache& engine_cache() {
  static EngineCache cache;
  return cache;
}

}  // namespace

std::vector<Output> parse_outputs(const std::vector<std::string>& names) {
  if (names.empty()) throw InputError("outputs: expected at least one of " + run_quantity_names_text() + " or status");
  std::vector<Output> out;
  for (const auto& n : names) {
    Output o;
    o.name = n;
    if (n != "status") {
      o.quantity = parse_run_quantity(n);
      if (!o.quantity) throw InputError("outputs: '" + n + "' is not " + run_quantity_names_text() + " or status");
    }
    out.push_back(o);
  }
  return out;
}

double output_value(const Output& output, const RunRecord& run) {
  if (!output.quantity) return static_cast<double>(static_cast<int>(run.status));
  return output.quantity->of(run);
}

Engine::Engine(const RunSettings& settings) : plant_gain_(settings.plant_gain) {
  label_ = choice_label(settings.controller);
  text_ = settings_as_study(settings, settings.controller.object ? std::string("controller") : label_);
  Study study = read_settings(text_);
  add_inputs(study, inputs_);
  if (!settings.controller.study.empty()) {
    const Study source = Study::from_file(settings.controller.study);
    add_inputs(source, inputs_);
    std::string labels;
    bool found = false;
    for (const auto& e : source.controllers) {
      if (e.label == settings.controller.label) {
        study.controllers.front() = e;
        found = true;
      }
      labels += (labels.empty() ? "" : ", ") + e.label;
    }
    if (!found) {
      throw InputError("controller: study '" + settings.controller.study.string() + "' has no entry '" +
                       settings.controller.label + "'; its entries are " + labels);
    }
  }
  if (settings.controller.object) study.controllers.front().controller = settings.controller.object;
  campaign_ = std::make_unique<Campaign>(std::move(study));
}

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;

const std::string& Engine::controller_label() const { return label_; }
const std::string& Engine::study_text() const { return text_; }
const std::vector<InputFile>& Engine::input_files() const { return inputs_; }

bool Engine::inputs_unchanged() const {
  return std::all_of(inputs_.begin(), inputs_.end(), [](const InputFile& f) { return file_content_hash(f.path) == f.hash; });
}

PlantParameters Engine::plant(std::span<const std::pair<std::string, double>> values) const {
  PlantParameters p;
  if (plant_gain_) p.command_gain = *plant_gain_;
  std::string why;
  for (const auto& [name, value] : values) {
    const PlantParameterInfo* info = find_plant_parameter(name);
    if (!info) throw InputError("plant: unknown parameter '" + name + "'; expected " + plant_parameter_names());
    if (!info->IsValidValue(value, &why)) throw InputError("plant: " + name + ": " + why);
    info->set_in(p, value);
  }
  if (!p.IsValid(&why)) throw InputError("plant: " + why);
  return p;
}

SimulationResult Engine::simulate(const PlantParameters& plant, std::uint64_t seed, bool history,
                                  bool delay_tolerance) const {
  const NoiseKey noise{seed, 0};
  return campaign_->run_plants(kOnly, kOnly, kOnly, std::span<const PlantParameters>(&plant, 1), noise, history,
                               delay_tolerance)
      .front();
}

std::vector<double> Engine::evaluate(std::span<const double> x, std::size_t rows, const std::vector<std::string>& parameters,
                                     const std::vector<Output>& outputs, std::uint64_t seed, int threads,
                                     const std::atomic<bool>* cancel) const {
  const std::size_t d = parameters.size();
  if (x.size() != rows * d) {
    throw InputError(fmt::format("X: {} values for {} rows of {} parameters", x.size(), rows, d));
  }
  std::vector<const PlantParameterInfo*> info;
  for (const auto& name : parameters) {
    info.push_back(find_plant_parameter(name));
    if (!info.back()) throw InputError("parameters: unknown parameter '" + name + "'; expected " + plant_parameter_names());
    for (std::size_t k = 0; k + 1 < info.size(); ++k) {
      if (info[k] == info.back()) throw InputError("parameters: '" + name + "' is given twice");
    }
  }
  // A plant outside the physical ranges is refused by the loop: run_plants records an error run.
  std::vector<PlantParameters> plants(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    if (plant_gain_) plants[i].command_gain = *plant_gain_;
    for (std::size_t k = 0; k < d; ++k) info[k]->set_in(plants[i], x[i * d + k]);
  }
  const NoiseKey noise{seed, 0};
  // delay_tolerance_ms costs about 8 runs a plant: searched only when it is asked for.
  const bool tolerance = std::any_of(outputs.begin(), outputs.end(), [](const Output& o) {
    return o.quantity && o.quantity->kind == RunQuantity::Kind::kDelayTolerance;
  });
  std::vector<double> out(rows * outputs.size(), std::numeric_limits<double>::quiet_NaN());
  const std::size_t chunks = (rows + kBatchLanes - 1) / kBatchLanes;
  tbb::task_arena arena(threads_or_available(threads));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      if ((cancel && cancel->load(std::memory_order_relaxed)) || interruption::requested()) return;
      const std::size_t first = c * kBatchLanes, count = std::min<std::size_t>(kBatchLanes, rows - first);
      const auto runs = campaign_->run_plants(kOnly, kOnly, kOnly,
                                              std::span<const PlantParameters>(plants.data() + first, count), noise,
                                              false, tolerance);
      for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t k = 0; k < outputs.size(); ++k) out[(first + i) * outputs.size() + k] = output_value(outputs[k], runs[i]);
      }
      if (c == 0) test_hooks::hold_point("evaluate-chunk-1");  // tests interrupt a running evaluate here
    });
  });
  if ((cancel && cancel->load()) || interruption::requested()) throw Cancelled{};
  return out;
}

std::shared_ptr<const Engine> shared_engine(const RunSettings& settings) {
  if (settings.controller.object) return std::make_shared<const Engine>(settings);
  EngineCache& cache = engine_cache();
  const ControllerChoice& c = settings.controller;
  std::string key = settings_as_study(settings, choice_label(c));
  key += "\n# in " + std::filesystem::current_path().string();
  if (!c.study.empty()) key += "\n# " + std::filesystem::absolute(c.study).string() + " " + c.label;
  std::shared_ptr<const Engine> cached;
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    for (auto it = cache.entries.begin(); it != cache.entries.end(); ++it) {
      if (it->first != key) continue;
      cached = it->second;
      cache.entries.erase(it);
      break;
    }
  }
  // Outside the lock (reading the files and building an engine may take a while): a cached
  // engine whose files changed is dropped, and one is built from the files as they are now.
  auto engine = cached && cached->inputs_unchanged() ? cached : std::make_shared<const Engine>(settings);
  cached.reset();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  cache.entries.remove_if([&](const auto& e) { return e.first == key; });  // another thread's, meanwhile
  cache.entries.emplace_front(key, engine);
  if (cache.entries.size() > EngineCache::kCapacity) cache.entries.pop_back();
  return engine;
}

void clear_engine_cache() {
  EngineCache& cache = engine_cache();
  std::list<std::pair<std::string, std::shared_ptr<const Engine>>> old;
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    old.swap(cache.entries);
  }
}  // the engines go here, outside the lock

}  // namespace rths::api
