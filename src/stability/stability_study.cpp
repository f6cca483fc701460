#include "rths/stability/stability_study.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <set>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>

#include <fmt/core.h>

#include "rths/error.hpp"
#include "io/file_provenance.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/stability/linearised_loop.hpp"
#include "rths/stability/stability_margins.hpp"
#include "rths/stats/stability_table.hpp"
#include "rths/stats/counter_random.hpp"
#include "rths/study/sampler.hpp"
#include "rths/version.hpp"
#include "util/interruption.hpp"
#include "util/utc_time.hpp"
#include "util/available_cpus.hpp"
#include "util/not_a_number.hpp"

namespace rths {
namespace {

constexpr const char* kStabilityFormat = "rths-stability";
// Version 2: each group adds margin_basis, one value per plant (version 1 is read with unknown), and
// non_smooth_states is over every plant, not the first.
constexpr std::int64_t kStabilityFormatVersion = 2;
constexpr std::size_t kMaxLeastStable = 1000;

/// The plants: Monte Carlo points of the study's distributions, keyed as the study's own
/// Monte Carlo samples are (so plant i is its perturbed sample i for the same seed).
std::vector<PlantParameters> draw_plants(const Study& study, std::uint64_t seed, std::uint64_t n,
                                         std::vector<double>& values, std::vector<std::string>& names) {
  std::vector<std::uint64_t> ids;
  for (const auto& p : study.parameters) ids.push_back(stable_hash("parameter:" + p.name));
  const UnitCubeSampler sampler(SamplingMethod::kMonteCarlo, seed, n, ids);
  names = study.varying_parameters();
  std::vector<PlantParameters> plants(n);
  values.assign(n * names.size(), 0.0);
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto u = sampler.point(i);
    std::size_t column = 0;
    for (std::size_t d = 0; d < study.parameters.size(); ++d) {
      const auto& spec = study.parameters[d];
      const double v = spec.distribution.quantile(spec.distribution.varies() ? u[d] : 0.5);
      find_plant_parameter(spec.name)->set_in(plants[i], v);
      if (spec.distribution.varies()) values[i * names.size() + column++] = v;
    }
  }
  return plants;
}

/// The group's margins of every plant, in parallel; a plant whose analysis fails has NaN.
void analyse_group(const StructureCase& structure, const ControllerEntry& entry, Fidelity fidelity,
                   const std::vector<PlantParameters>& plants, const StabilityStudyOptions& o,
                   StabilityFile::Group& g, std::atomic<std::uint64_t>& done, std::uint64_t total,
                   std::chrono::steady_clock::time_point start) {
  const std::size_t n = plants.size();
  g.stability_margin_per_s.assign(n, kNaN);
  g.delay_margin_ms.assign(n, kNaN);
  g.least_damped_frequency_Hz.assign(n, kNaN);
  g.least_damped_damping_ratio.assign(n, kNaN);
  g.margin_basis.assign(n, margin_basis::kUnknown);
  std::set<std::string> non_smooth;
  LinearisationOptions lin;
  lin.fidelity = fidelity;
  StabilityOptions so;
  so.delay_margin = o.delay_margin;
  std::mutex failure_mutex, progress_mutex;
  double last_report = -1e9;
  std::uint64_t failed = 0;
  std::size_t first_failed = n;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
    if (interruption::requested()) return;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      PlantParameters p = plants[i];
      if (entry.plant_gain) p.command_gain = *entry.plant_gain;
      try {
        const auto loop = linearise_loop(structure, kDt_s, p, *entry.controller, lin);
        const auto m = stability_margins(loop, so);
        g.stability_margin_per_s[i] = m.stability_margin_per_s;
        g.delay_margin_ms[i] = m.delay_margin_ms;
        g.least_damped_frequency_Hz[i] = m.least_damped_frequency_Hz;
        g.least_damped_damping_ratio[i] = m.least_damped_damping_ratio;
        g.margin_basis[i] = margin_basis_of(loop);
        if (!loop.non_smooth_states.empty()) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          non_smooth.insert(loop.non_smooth_states.begin(), loop.non_smooth_states.end());
        }
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        ++failed;
        if (i < first_failed) {  // the lowest index's message, whatever the scheduling
          first_failed = i;
          g.first_failure = fmt::format("plant {}: {}", i, e.what());
        }
      }
    }
    const std::uint64_t now_done = done.fetch_add(r.size()) + r.size();
    if (o.progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::lock_guard<std::mutex> lock(progress_mutex);
      if (s - last_report >= 0.2 || now_done == total) {
        last_report = s;
        o.progress(now_done, total, s);
      }
    }
  });
  if (interruption::requested()) {
    throw std::runtime_error(fmt::format("interrupted by {}", interruption::signal_name(interruption::signal_number())));
  }
  g.failed = failed;
  g.non_smooth_states.assign(non_smooth.begin(), non_smooth.end());
  // The least stable plants: smallest margin first, ties by index (NaN last, not listed).
  std::vector<std::uint64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto k = std::min<std::size_t>(o.least_stable, n);
  const auto before = [&](std::uint64_t a, std::uint64_t b) {
    const double x = g.stability_margin_per_s[a], y = g.stability_margin_per_s[b];
    if (std::isnan(x) != std::isnan(y)) return std::isnan(y);
    if (x != y) return x < y;
    return a < b;
  };
  std::partial_sort(order.begin(), order.begin() + static_cast<long>(k), order.end(), before);
  for (std::size_t j = 0; j < k; ++j) {
    if (!std::isnan(g.stability_margin_per_s[order[j]])) g.least_stable.push_back(order[j]);
  }
}

void write_contents(h5::Id root, const StabilityFile& f) {
  h5::write_attribute(root, "format", std::string(kStabilityFormat));
  h5::write_attribute(root, "format_version", kStabilityFormatVersion);
  h5::write_attribute(root, "study_name", f.study_name);
  h5::write_attribute(root, "study_hash", f.study_hash);
  h5::write_attribute(root, "seed", static_cast<std::int64_t>(f.seed));
  h5::write_attribute(root, "samples", static_cast<std::int64_t>(f.samples));
  h5::write_attribute(root, "first_study_sample", f.first_study_sample);
  h5::write_attribute(root, "delay_margin", static_cast<std::int64_t>(f.delay_margin ? 1 : 0));
  h5::write_provenance(root, f);
  h5::Handle plants = h5::create_group(root, "plants");
  h5::write_string_vector(plants.id(), "parameter_names", f.parameter_names, "the varying parameters, in order");
  h5::write_string_vector(plants.id(), "parameter_units", f.parameter_units, "their units");
  h5::write_matrix(plants.id(), "values", f.parameter_values, f.samples, f.parameter_names.size(), "parameter units",
                   "plants (rows) x parameter_names: the study's Monte Carlo samples for this seed");
  std::vector<std::string> controllers, case_names;
  for (const auto& g : f.groups) {
    if (std::find(controllers.begin(), controllers.end(), g.controller) == controllers.end()) controllers.push_back(g.controller);
    if (std::find(case_names.begin(), case_names.end(), g.case_name) == case_names.end()) case_names.push_back(g.case_name);
  }
  h5::Handle index = h5::create_group(root, "index");
  h5::write_string_vector(index.id(), "controllers", controllers, "the study's controller entries, in order");
  h5::write_string_vector(index.id(), "cases", case_names, "its cases, in order");
  h5::Handle groups = h5::create_group(root, "stability");
  for (const auto& g : f.groups) {
    h5::Handle c = h5::exists(groups.id(), g.controller) ? h5::open_group(groups.id(), g.controller)
                                                           : h5::create_group(groups.id(), g.controller);
    h5::Handle k = h5::create_group(c.id(), "case" + g.case_name);
    h5::write_attribute(k.id(), "case", g.case_name);
    h5::write_attribute(k.id(), "failed", static_cast<std::int64_t>(g.failed));
    h5::write_attribute(k.id(), "first_failure", g.first_failure);
    h5::write_vector(k.id(), "stability_margin", g.stability_margin_per_s, "1/s",
                     "-ln(spectral radius)/dt of each plant's linearised loop (docs/model.md section 13); NaN failed");
    h5::write_vector(k.id(), "delay_margin_ms", g.delay_margin_ms, "ms",
                     "smallest added command delay that destabilises it: 0 unstable, inf none up to 1000 ms");
    h5::write_vector(k.id(), "least_damped_frequency", g.least_damped_frequency_Hz, "Hz", "the least-damped mode");
    h5::write_vector(k.id(), "least_damped_damping_ratio", g.least_damped_damping_ratio, "1",
                     "its damping ratio (negative: growing)");
    std::vector<std::int64_t> least(g.least_stable.begin(), g.least_stable.end());
    h5::write_int64_vector(k.id(), "least_stable", least, "plant indices, the smallest stability_margin first");
    h5::write_string_vector(k.id(), "non_smooth_states", g.non_smooth_states,
                            "states where the law is not smooth at rest (at some plant)");
    std::vector<std::int8_t> basis(g.margin_basis.begin(), g.margin_basis.end());
    h5::write_int8_vector(k.id(), "margin_basis", basis,
                          "how each plant's margins were obtained: 0 exact, else the sum of 1 linearised, 2 non-smooth, "
                          "4 frozen; -1 analysis failed (docs/model.md section 13)");
  }
}

}  // namespace

bool StabilityStudyOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (samples < 1 || samples > 100000000) return fail(fmt::format("--samples {}: expected 1 to 100000000", samples));
  if (threads < 0) return fail(fmt::format("--threads {}: expected >= 0", threads));
  if (least_stable > kMaxLeastStable) return fail(fmt::format("least_stable {}: expected at most 1000", least_stable));
  return true;
}

StabilityFile run_stability_study(const Study& study, const StabilityStudyOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const auto start = std::chrono::steady_clock::now();
  StabilityFile f;
  f.study_name = study.name;
  f.study_hash = study.hash();
  f.study_text = study.text;
  f.rths_version = kVersion;
  f.git_commit = kGitCommit;
  f.created_utc = utc_now();
  f.numerics_version = kNumericsVersion;
  f.seed = o.seed.value_or(study.seed);
  f.samples = o.samples;
  if (study.method == SamplingMethod::kMonteCarlo && f.seed == study.seed) f.first_study_sample = study.nominal_sample ? 1 : 0;
  f.delay_margin = o.delay_margin;
  const auto plants = draw_plants(study, f.seed, o.samples, f.parameter_values, f.parameter_names);
  for (const auto& name : f.parameter_names) f.parameter_units.push_back(find_plant_parameter(name)->unit);
  std::vector<StructureCase> cases;
  for (const auto& c : study.cases) {
    cases.push_back(StructureCase::from_name_or_file(c.source));
    cases.back().name = c.label;
  }
  const std::uint64_t total = o.samples * study.controllers.size() * study.cases.size();
  std::atomic<std::uint64_t> done{0};
  tbb::task_arena arena(threads_or_available(o.threads));
  arena.execute([&] {
    for (const auto& entry : study.controllers) {
      for (std::size_t k = 0; k < study.cases.size(); ++k) {
        StabilityFile::Group g;
        g.controller = entry.label;
        g.case_name = study.cases[k].label;
        analyse_group(cases[k], entry, entry.fidelity.value_or(study.fidelity), plants, o, g, done, total, start);
        f.groups.push_back(std::move(g));
      }
    }
  });
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

std::filesystem::path default_stability_output(const Study& study) {
  std::filesystem::path p = study.output;
  if (p.extension() == ".h5") p.replace_extension();
  p += ".stability.h5";
  return p;
}

void StabilityFile::write(const std::filesystem::path& path) const {
  h5::write_file_atomically(path, "stability file", "stability-tmp", [&](h5::Id root) { write_contents(root, *this); });
}

bool StabilityFile::is_stability_file(const std::filesystem::path& path) { return h5::file_format(path) == kStabilityFormat; }

StabilityFile StabilityFile::read(const std::filesystem::path& path) {
  StabilityFile f;
  try {
    h5::Handle file = h5::open_file_read(path);
    const h5::Id root = file.id();
    if (h5::read_string_attribute(root, "format") != kStabilityFormat) throw InputError("not a stability file");
    const auto version = h5::read_int_attribute(root, "format_version");
    if (version < 1 || version > kStabilityFormatVersion) {
      throw InputError(fmt::format("format_version {} is newer than this rths reads ({})", version, kStabilityFormatVersion));
    }
    f.study_name = h5::read_string_attribute(root, "study_name");
    f.study_hash = h5::read_string_attribute(root, "study_hash");
    f.seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "seed"));
    f.samples = static_cast<std::uint64_t>(h5::read_int_attribute(root, "samples"));
    if (h5::has_attribute(root, "first_study_sample")) f.first_study_sample = h5::read_int_attribute(root, "first_study_sample");
    f.delay_margin = h5::read_int_attribute(root, "delay_margin") != 0;
    h5::read_provenance(root, f);
    f.parameter_names = h5::read_string_vector(root, "plants/parameter_names");
    f.parameter_units = h5::read_string_vector(root, "plants/parameter_units");
    std::size_t rows = 0, cols = 0;
    f.parameter_values = h5::read_matrix(root, "plants/values", rows, cols);
    if (rows != f.samples || cols != f.parameter_names.size()) throw InputError("plants/values has the wrong shape");
    // The groups, controller-major, as index/controllers and index/cases list them.
    const auto controllers = h5::read_string_vector(root, "index/controllers");
    const auto case_names = h5::read_string_vector(root, "index/cases");
    for (const auto& label : controllers) {
      for (const auto& c : case_names) {
        const std::string p = "stability/" + label + "/case" + c;
        if (!h5::exists(root, p)) throw InputError(p + " is missing");
        Group g;
        g.controller = label;
        g.case_name = c;
        h5::Handle k = h5::open_group(root, p);
        g.failed = static_cast<std::uint64_t>(h5::read_int_attribute(k.id(), "failed"));
        g.first_failure = h5::read_string_attribute(k.id(), "first_failure");
        g.stability_margin_per_s = h5::read_vector(k.id(), "stability_margin");
        g.delay_margin_ms = h5::read_vector(k.id(), "delay_margin_ms");
        g.least_damped_frequency_Hz = h5::read_vector(k.id(), "least_damped_frequency");
        g.least_damped_damping_ratio = h5::read_vector(k.id(), "least_damped_damping_ratio");
        for (auto i : h5::read_int64_vector(k.id(), "least_stable")) g.least_stable.push_back(static_cast<std::uint64_t>(i));
        g.non_smooth_states = h5::read_string_vector(k.id(), "non_smooth_states");
        if (version >= 2) {
          for (auto b : h5::read_int8_vector(k.id(), "margin_basis")) g.margin_basis.push_back(static_cast<std::uint8_t>(b));
        } else {
          g.margin_basis.assign(f.samples, margin_basis::kUnknown);
        }
        if (g.margin_basis.size() != f.samples) throw InputError(p + "/margin_basis does not have `samples` rows");
        for (const auto* v : {&g.stability_margin_per_s, &g.delay_margin_ms, &g.least_damped_frequency_Hz,
                              &g.least_damped_damping_ratio}) {
          if (v->size() != f.samples) throw InputError(p + ": datasets do not have `samples` rows");
        }
        for (auto i : g.least_stable) {
          if (i >= f.samples) throw InputError(p + "/least_stable: an index beyond the plants");
        }
        f.groups.push_back(std::move(g));
      }
    }
  } catch (const InputError& e) {
    throw InputError("stability file '" + path.string() + "': " + e.what());
  }
  return f;
}

std::vector<Table> stability_file_tables(const StabilityFile& f) {
  std::vector<StabilityGroup> groups;
  for (const auto& g : f.groups) {
    groups.push_back({g.controller, g.case_name, g.stability_margin_per_s, g.delay_margin_ms, g.margin_basis, {}});
  }
  std::vector<Table> out;
  out.push_back(stability_table(groups,
                                fmt::format("Stability of the linearised loop, study {} ({} plants per controller and "
                                            "case, Monte Carlo, seed {}): plants whose analysis failed (counted "
                                            "apart, neither stable nor unstable), plants whose loop is unstable "
                                            "(stability_margin <= 0) and that probability over the plants analysed "
                                            "with its exact Clopper-Pearson 95 % interval; medians of stability_margin "
                                            "(1/s) and delay_margin_ms (ms); the margins' basis (exact: a linear law; "
                                            "linearised, non-smooth: at rest, where a simulation may differ, see "
                                            "delay_tolerance_ms; frozen: adaptation held) (docs/model.md section 13)",
                                            f.study_name, f.samples, f.seed),
                                "tab:" + f.study_name + "-stability", false));
  Table t;
  const bool numbered = f.first_study_sample >= 0;  // the plants are the study's own samples
  t.title = fmt::format("The least stable plants of each controller and case, study {}: the smallest stability_margin "
                        "first; {}",
                        f.study_name,
                        numbered ? "sample: the study's sample number for this seed (one within its samples is a run of it: rths "
                                   "simulate --study ... --sample N)"
                                 : fmt::format("plant i: the i-th Monte Carlo plant for seed {} (the study samples "
                                               "otherwise or with another seed: not its sample numbers)",
                                               f.seed));
  t.label = "tab:" + f.study_name + "-least-stable";
  t.headers = {"controller", "case", numbered ? "sample" : "plant", "stability_margin", "delay_margin_ms",
               "least-damped Hz", "zeta"};
  for (const auto& n : f.parameter_names) t.headers.push_back(n);
  t.latex_group_columns = 2;
  for (const auto& g : f.groups) {
    t.group_starts.push_back(t.rows.size());
    for (auto i : g.least_stable) {
      const std::int64_t number = static_cast<std::int64_t>(i) + (numbered ? f.first_study_sample : 0);
      std::vector<Cell> row = {g.controller, g.case_name, Cell::integer(number),
                               Cell::number(g.stability_margin_per_s[i], 3), Cell::number(g.delay_margin_ms[i], 3),
                               Cell::number(g.least_damped_frequency_Hz[i], 2),
                               Cell::number(g.least_damped_damping_ratio[i], 4)};
      for (std::size_t p = 0; p < f.parameter_names.size(); ++p) {
        row.push_back(Cell::number(f.parameter_values[i * f.parameter_names.size() + p], 4));
      }
      t.rows.push_back(std::move(row));
    }
  }
  out.push_back(std::move(t));
  return out;
}

}  // namespace rths
