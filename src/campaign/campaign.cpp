#include "rths/campaign/campaign.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/stability/delay_tolerance.hpp"
#include "rths/stability/stability_margins.hpp"

namespace rths {
namespace {

void set_parameter(PlantParameters& p, const std::string& name, double v) {
  const PlantParameterInfo* info = find_plant_parameter(name);
  if (!info) throw std::logic_error("unknown plant parameter " + name);
  info->set_in(p, v);
}

/// Every run of a campaign records its loop's stability margins (docs/model.md §13) beside its
/// J1–J9; the analysis runs after the simulation (and after a serial controller's run lock, which
/// it takes again).
SimulationResult with_margins(SimulationResult run, const Scenario& scenario, const PlantParameters& plant,
                              const Controller& controller, Fidelity fidelity) {
  record_stability_margins(scenario.structure, scenario.dt_s, plant, controller, fidelity, run);
  return run;
}

}  // namespace

Campaign::Campaign(Study study)
    : study_(std::move(study)),
      runs_(study_.num_samples(), study_.controllers.size(), study_.cases.size(), study_.motions.size()) {
  for (const auto& e : study_.controllers) {
    if (!e.controller) throw std::logic_error("Campaign: controller '" + e.label + "' was not built by the study reader");
  }
  (void)simd_target_in_use();  // refuses a bad RTHS_SIMD_TARGET now, not in a worker

  // Plants: one unit-cube point per perturbed sample, mapped by each parameter's inverse CDF.
  plants_.resize(study_.num_samples());
  if (study_.method == SamplingMethod::kFile) {
    // A design file's rows, as they are; the parameters it does not name stay nominal.
    const DesignFile& design = study_.design_plants;
    for (std::uint64_t i = 0; i < study_.num_samples(); ++i) {
      if (is_nominal(i)) continue;
      const auto& row = design.rows.at(study_.nominal_sample ? i - 1 : i);
      for (std::size_t k = 0; k < design.columns.size(); ++k) set_parameter(plants_[i], design.columns[k], row[k]);
    }
  } else if (study_.method == SamplingMethod::kSaltelli) {
    // The design spans the varying parameters only; fixed ones keep their value.
    const SaltelliDesign design(study_.seed, study_.saltelli_base, study_.varying_parameters().size());
    for (std::uint64_t i = 0; i < study_.num_samples(); ++i) {
      if (is_nominal(i)) continue;
      const auto u = design.point(study_.nominal_sample ? i - 1 : i);
      std::size_t d = 0;
      for (const auto& p : study_.parameters) {
        set_parameter(plants_[i], p.name, p.distribution.quantile(p.distribution.varies() ? u[d++] : 0.5));
      }
    }
  } else {
    std::vector<std::uint64_t> ids;
    for (const auto& p : study_.parameters) ids.push_back(stable_hash("parameter:" + p.name));
    const UnitCubeSampler sampler(study_.method, study_.seed, study_.perturbed_samples, ids);
    for (std::uint64_t i = 0; i < study_.num_samples(); ++i) {
      if (is_nominal(i)) continue;
      const auto u = sampler.point(study_.nominal_sample ? i - 1 : i);
      for (std::size_t d = 0; d < study_.parameters.size(); ++d) {
        set_parameter(plants_[i], study_.parameters[d].name, study_.parameters[d].distribution.quantile(u[d]));
      }
    }
  }

  // The cases and records, read now (so that a file that cannot be read fails here); their
  // scenarios are prepared when a run first needs them.
  for (const auto& c : study_.cases) {
    cases_.push_back(StructureCase::from_name_or_file(c.source));
    cases_.back().name = c.label;
  }
  for (const auto& m : study_.motions) motions_.push_back(m.record ? *m.record : GroundMotion::from_name_or_file(m.source));
  scenarios_ = std::make_unique<ScenarioHolder[]>(num_scenarios());
}

std::vector<double> Campaign::parameter_values(std::uint64_t sample) const { return parameter_values_of(plant(sample)); }

PlantParameters Campaign::plant_at(std::span<const double> unit) const {
  PlantParameters p;
  std::size_t d = 0;
  for (const auto& spec : study_.parameters) {
    if (!spec.distribution.varies()) {
      set_parameter(p, spec.name, spec.distribution.quantile(0.5));
      continue;
    }
    if (d >= unit.size()) throw std::logic_error("Campaign::plant_at: fewer coordinates than varying parameters");
    set_parameter(p, spec.name, spec.distribution.quantile(unit[d++]));
  }
  return p;
}

std::vector<SimulationResult> Campaign::run_plants(std::uint32_t controller_index, std::uint32_t case_index,
                                                   std::uint32_t motion, std::span<const PlantParameters> plants,
                                                   const NoiseKey& noise, bool record_history,
                                                   bool delay_tolerance) const {
  const auto& entry = study_.controllers.at(controller_index);
  const Controller& c = controller(controller_index);
  SimulationOptions o = options(RunKey{0, controller_index, case_index, motion}, false);
  o.noise_key = noise;
  SimulationOptions with_history = o;
  with_history.record_history = true;
  std::vector<PlantParameters> with_gain(plants.begin(), plants.end());
  if (entry.plant_gain) {
    for (auto& p : with_gain) p.command_gain = *entry.plant_gain;
  }
  const auto scene = scenario(case_index, motion);
  std::vector<SimulationResult> out;
  const auto alone = [&](const PlantParameters& p) {
    try {
      return with_margins(simulate(*scene, p, c, record_history ? with_history : o), *scene, p, c, o.fidelity);
    } catch (const std::exception& e) {  // e.g. a plant that is not physical
      SimulationResult r;
      r.status = RunStatus::kError;
      r.message = e.what();
      r.force_margin = r.command_margin = -2.0;  // stopped before the first tick
      for (auto& j : r.criteria.j) j = std::numeric_limits<double>::quiet_NaN();
      return r;
    }
  };
  for (std::size_t start = 0; start < with_gain.size(); start += kBatchLanes) {
    const std::size_t count = std::min<std::size_t>(kBatchLanes, with_gain.size() - start);
    const std::span<const PlantParameters> part(with_gain.data() + start, count);
    if (count == 1 || record_history || !has_batched_form(c)) {
      for (const auto& p : part) out.push_back(alone(p));
      continue;
    }
    try {
      auto results = simulate_batch(*scene, part, c, std::vector<SimulationOptions>(count, o));
      for (std::size_t i = 0; i < count; ++i) out.push_back(with_margins(std::move(results[i]), *scene, part[i], c, o.fidelity));
    } catch (const InputError&) {  // a plant the loop refuses: each run records its error
      for (const auto& p : part) out.push_back(alone(p));
    }
  }
  if (delay_tolerance || study_.stability.delay_tolerance) {
    record_delay_tolerances(out, with_gain, std::vector<SimulationOptions>(out.size(), o), *scene, c, study_.stability.tolerance);
  }
  return out;
}

std::vector<double> Campaign::parameter_values_of(const PlantParameters& p) const {
  std::vector<double> out;
  for (const auto& spec : study_.parameters) out.push_back(find_plant_parameter(spec.name)->value_in(p));
  return out;
}

NoiseKey Campaign::noise_key(const RunKey& k) const {
  std::uint64_t stream = stable_hash("case:" + study_.cases.at(k.case_index).label);
  stream ^= stable_hash("motion:" + study_.motions.at(k.motion).label) * 0x9e3779b97f4a7c15ull;
  stream ^= k.sample * 0xbf58476d1ce4e5b9ull;
  return {study_.seed, stream};
}

SimulationOptions Campaign::options(const RunKey& k, bool record_history) const {
  const auto& entry = study_.controllers.at(k.controller);
  SimulationOptions o;
  o.fidelity = entry.fidelity.value_or(study_.fidelity);
  o.tracking_signal = entry.tracking_signal.value_or(study_.tracking_signal);
  o.noise_key = noise_key(k);
  o.record_history = record_history;
  return o;
}

PlantParameters Campaign::run_plant(const RunKey& k) const {
  PlantParameters p = plant(k.sample);
  if (const auto& g = study_.controllers.at(k.controller).plant_gain) p.command_gain = *g;
  return p;
}

Campaign::ScenarioHolder& Campaign::holder(std::uint32_t case_index, std::uint32_t motion) const {
  if (case_index >= cases_.size() || motion >= motions_.size()) {
    throw std::out_of_range("Campaign: no scenario for case " + std::to_string(case_index) + ", motion " +
                            std::to_string(motion));
  }
  return scenarios_[scenario_index(RunKey{0, 0, case_index, motion})];
}

std::shared_ptr<const Scenario> Campaign::scenario(std::uint32_t case_index, std::uint32_t motion) const {
  ScenarioHolder& s = holder(case_index, motion);
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.scenario) {
    auto made = std::make_shared<Scenario>(
        Scenario::make(cases_[case_index], motions_[motion], study_.motions[motion].intensity));
    made->motion_name = study_.motions[motion].label;
    s.scenario = std::move(made);
  }
  return s.scenario;
}

void Campaign::release_scenario(std::uint32_t case_index, std::uint32_t motion) const {
  ScenarioHolder& s = holder(case_index, motion);
  const std::lock_guard<std::mutex> lock(s.mutex);
  s.scenario.reset();
}

bool Campaign::holds_scenario(std::uint32_t case_index, std::uint32_t motion) const {
  ScenarioHolder& s = holder(case_index, motion);
  const std::lock_guard<std::mutex> lock(s.mutex);
  return s.scenario != nullptr;
}

bool Campaign::batched(std::uint32_t controller_index) const { return has_batched_form(controller(controller_index)); }

std::vector<SimulationResult> Campaign::run_batch(std::span<const RunKey> keys) const {
  if (keys.empty()) return {};
  return run_batch(keys, controller(keys.front().controller));
}

std::vector<SimulationResult> Campaign::run_batch(std::span<const RunKey> keys, const Controller& controller) const {
  std::vector<SimulationResult> out;
  if (keys.empty()) return out;
  const RunKey& first = keys.front();
  for (const auto& k : keys) {
    if (k.controller != first.controller || k.case_index != first.case_index || k.motion != first.motion) {
      throw std::logic_error("Campaign::run_batch: runs of different controllers, cases or motions");
    }
  }
  if (keys.size() == 1 || !has_batched_form(controller)) {
    for (const auto& k : keys) out.push_back(run(k, controller));
    return out;
  }
  if (keys.size() > kBatchLanes) {  // kBatchLanes at a time
    for (std::size_t start = 0; start < keys.size(); start += kBatchLanes) {
      auto part = run_batch(keys.subspan(start, std::min<std::size_t>(kBatchLanes, keys.size() - start)), controller);
      for (auto& r : part) out.push_back(std::move(r));
    }
    return out;
  }
  std::vector<PlantParameters> plants;
  std::vector<SimulationOptions> options;
  for (const auto& k : keys) {
    plants.push_back(run_plant(k));
    options.push_back(this->options(k, false));
  }
  try {
    const auto scene = scenario(first.case_index, first.motion);
    auto results = simulate_batch(*scene, plants, controller, options);
    for (std::size_t i = 0; i < results.size(); ++i) {
      results[i] = with_margins(std::move(results[i]), *scene, plants[i], controller, options[i].fidelity);
    }
    if (study_.stability.delay_tolerance) record_delay_tolerances(results, plants, options, *scene, controller, study_.stability.tolerance);
    return results;
  } catch (const InputError&) {  // options the loop refuses: each run records its error, as run() does
    for (const auto& k : keys) out.push_back(run(k, controller));
    return out;
  }
  // Anything else (std::logic_error: a kernel defect; std::bad_alloc) propagates: the runner
  // stops the campaign with a message naming the batch, the journal keeping what was committed.
  // Retrying run by run would hide a defect as a slowdown.
}

SimulationResult Campaign::run(const RunKey& k, bool record_history) const {
  return run(k, controller(k.controller), record_history);
}

SimulationResult Campaign::run(const RunKey& k, const Controller& controller, bool record_history) const {
  try {
    const auto scene = scenario(k.case_index, k.motion);
    const PlantParameters plant = run_plant(k);
    const SimulationOptions o = options(k, record_history);
    SimulationResult r = with_margins(simulate(*scene, plant, controller, o), *scene, plant, controller, o.fidelity);
    // A replay for its time histories (history_replay.cpp) needs none of the tolerance's probes.
    if (study_.stability.delay_tolerance && !record_history) {
      record_delay_tolerances(std::span<SimulationResult>(&r, 1), std::span<const PlantParameters>(&plant, 1),
                              std::span<const SimulationOptions>(&o, 1), *scene, controller, study_.stability.tolerance);
    }
    return r;
  } catch (const std::exception& e) {  // e.g. a sampled plant that is not physical
    SimulationResult r;
    r.status = RunStatus::kError;
    r.message = e.what();
    for (auto& c : r.criteria.j) c = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
}

}  // namespace rths
