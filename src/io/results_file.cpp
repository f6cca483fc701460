#include "rths/io/results_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include "rths/error.hpp"
#include "io/history_datasets.hpp"
#include "rths/io/hdf5_file.hpp"

namespace rths {
namespace {

constexpr const char* kResultsFormat = "rths-results";
// Version 2 (rths 0.2): runs numbered combination-major (run_index.hpp), which changes which runs
// a shard file holds; the layout is that of version 1, which is still read. Version 3 (rths
// 0.3): every combination adds force_margin, peak_command and command_margin; files of versions
// 1 and 2 are read with NaN margins. Version 4: every combination adds stability_margin and
// delay_margin_ms (docs/model.md §13); older files are read with NaN stability margins. Version 5:
// every combination adds margin_basis, delay_tolerance_ms and delay_tolerance_capped; older files
// are read with an unknown basis and NaN tolerances.
constexpr std::int64_t kResultsFormatVersion = 5;
constexpr std::int64_t kFirstVersionWithMargins = 3;
constexpr std::int64_t kFirstVersionWithStability = 4;
constexpr std::int64_t kFirstVersionWithTolerance = 5;
constexpr std::int64_t kOldestReadableVersion = 1;
constexpr std::size_t kJ = kNumCriteria;
constexpr std::int8_t kUnknownBasis = -1;  // margin_basis::kUnknown as stored
constexpr const char* kStatusMeaning = "-1 pending, 0 ok, 1 force_limit, 2 diverged, 3 error";

/// "<controller>/case<c>/<motion>" of combination c.
std::string combination_group(const ResultsFile& f, std::size_t c) {
  const RunKey k = f.run_index().combination_key(c);
  return f.controllers[k.controller] + "/" + case_group_name(f.cases[k.case_index]) + "/" + f.motions[k.motion];
}

std::string combination_path(const ResultsFile& f, std::size_t c) { return "runs/" + combination_group(f, c); }

h5::Handle ensure_groups(h5::Id root, const std::string& path) {
  std::size_t pos = 0;
  while (true) {
    const auto next = path.find('/', pos);
    const std::string prefix = path.substr(0, next);
    if (!h5::exists(root, prefix)) h5::create_group(root, prefix);
    if (next == std::string::npos) return h5::open_group(root, path);
    pos = next + 1;
  }
}

void write_history(h5::Id root, const ResultsFile& f, const ResultsFile::KeptHistory& k);

/// The root attributes (identity, provenance, progress) and the study's text.
void write_root(h5::Id root, const ResultsFile& f) {
  h5::write_attribute(root, "format", std::string(kResultsFormat));
  h5::write_attribute(root, "format_version", kResultsFormatVersion);
  h5::write_attribute(root, "study_name", f.study_name);
  h5::write_attribute(root, "study_hash", f.study_hash);
  h5::write_attribute(root, "method", f.method);
  h5::write_attribute(root, "seed", static_cast<std::int64_t>(f.seed));
  h5::write_attribute(root, "rths_version", f.rths_version);
  h5::write_attribute(root, "numerics_version", f.numerics_version);
  h5::write_attribute(root, "git_commit", f.git_commit);
  h5::write_attribute(root, "started_at", f.started_at);
  h5::write_attribute(root, "finished_at", f.finished_at);
  if (!f.warnings.empty()) {
    std::string lines;
    for (const auto& w : f.warnings) lines += (lines.empty() ? "" : "\n") + w;
    h5::write_attribute(root, "warnings", lines);
  }
  h5::write_attribute(root, "complete", std::int64_t{f.complete ? 1 : 0});
  h5::write_attribute(root, "shard_index", static_cast<std::int64_t>(f.shard_index));
  h5::write_attribute(root, "shard_count", static_cast<std::int64_t>(f.shard_count));
  h5::write_attribute(root, "num_samples", static_cast<std::int64_t>(f.num_samples));
  h5::write_attribute(root, "runs_total", static_cast<std::int64_t>(f.num_samples * f.num_combinations()));
  h5::write_attribute(root, "runs_done", static_cast<std::int64_t>(f.runs_done()));
  h5::write_string(root, "study", f.study_text);
}

/// /index: the labels, the parameters with their units, symbols and distributions.
void write_index(h5::Id root, const ResultsFile& f) {
  h5::Handle index = h5::create_group(root, "index");
  h5::write_string_vector(index.id(), "parameters", f.parameter_names, "uncertain plant parameters");
  h5::write_string_vector(index.id(), "parameter_units", f.parameter_units, "units of the parameters");
  if (!f.parameter_symbols.empty()) {
    h5::write_string_vector(index.id(), "parameter_symbols", f.parameter_symbols, "LaTeX symbols of the parameters");
  }
  h5::write_string_vector(index.id(), "parameter_distributions", f.parameter_distributions, "how each was drawn");
  h5::write_string_vector(index.id(), "controllers", f.controllers, "controller labels, study order");
  h5::write_string_vector(index.id(), "controller_types", f.controller_types, "controller types");
  h5::write_string_vector(index.id(), "cases", f.cases, "case labels");
  h5::write_string_vector(index.id(), "motions", f.motions, "motion labels");
  h5::write_vector(index.id(), "motion_intensities", f.motion_intensities, "1", "scale on each motion");
  h5::write_string_vector(index.id(), "design_parameters", f.design_parameters,
                          "saltelli: the design's dimensions (blocks A, B, AB_1..AB_d of saltelli_base samples)");
  h5::write_attribute(index.id(), "saltelli_base", static_cast<std::int64_t>(f.saltelli_base));
}

/// /samples: each parameter's sampled values, one column per parameter, and the nominal flags.
void write_samples(h5::Id root, const ResultsFile& f) {
  h5::Handle samples = h5::create_group(root, "samples");
  const std::size_t n = f.num_samples;
  for (std::size_t p = 0; p < f.parameter_names.size(); ++p) {
    std::vector<double> column(n);
    for (std::size_t i = 0; i < n; ++i) column[i] = f.sample_values[i * f.parameter_names.size() + p];
    h5::write_vector(samples.id(), f.parameter_names[p], column, f.parameter_units[p],
                     "sampled " + f.parameter_names[p] + ": " + f.parameter_distributions[p]);
  }
  h5::write_int8_vector(samples.id(), "nominal", f.nominal, "1 for the nominal plant (sample 0)");
}

/// /runs/CONTROLLER/CASE/MOTION: every combination's J1-J9, statuses, stop times and messages.
void write_runs(h5::Id root, const ResultsFile& f) {
  h5::create_group(root, "runs");
  for (std::size_t c = 0; c < f.combinations.size(); ++c) {
    const auto& r = f.combinations[c];
    h5::Handle g = ensure_groups(root, combination_path(f, c));
    h5::write_matrix(g.id(), "J", r.criteria, f.num_samples, kJ, criteria_units_text(),
                     "criteria " + criteria_span_text() + " per sample (rows), NaN where the run has none");
    h5::write_int8_vector(g.id(), "status", r.status, kStatusMeaning);
    h5::write_vector(g.id(), "stop_time", r.stop_time_s, "s", "time of the last tick simulated");
    h5::write_vector(g.id(), "peak_force", r.peak_force_N, "N", "peak actuator force");
    h5::write_int8_vector(g.id(), "force_saturated", r.force_saturated, "1 if the force limit was reached");
    h5::write_vector(g.id(), "force_margin", r.force_margin, "1",
                     "1 - peak |f| / F_limit over the ticks and RK4 stages; a run that stopped early: -1 - the share "
                     "of the motion not simulated (docs/model.md section 9)");
    h5::write_vector(g.id(), "peak_command", r.peak_command_m, "m", "peak |command y_gc| at the ticks");
    h5::write_vector(g.id(), "command_margin", r.command_margin, "1",
                     "1 - peak |y_gc| / 3.8 m (the D/A range); graded as force_margin");
    h5::write_vector(g.id(), "stability_margin", r.stability_margin_per_s, "1/s",
                     "-ln(spectral radius)/dt of the linearised loop's one-tick map: <= 0 unstable, NaN where the "
                     "analysis failed (docs/model.md section 13)");
    h5::write_vector(g.id(), "delay_margin_ms", r.delay_margin_ms, "ms",
                     "smallest added command delay that destabilises the linearised loop: 0 unstable already, inf "
                     "none up to 1000 ms (docs/model.md section 13)");
    h5::write_int8_vector(g.id(), "margin_basis", r.margin_basis,
                          "how the two margins were obtained: 0 exact, else the sum of 1 linearised, 2 non-smooth, "
                          "4 frozen; -1 no analysis (docs/model.md section 13)");
    h5::write_vector(g.id(), "delay_tolerance_ms", r.delay_tolerance_ms, "ms",
                     "largest whole-tick added command delay with which the run still finishes ok, by simulation: "
                     "-dt when it is not ok without, NaN not computed (docs/model.md section 13)");
    h5::write_int8_vector(g.id(), "delay_tolerance_capped", r.delay_tolerance_capped,
                          "1 when the run is ok at the search's cap: its tolerance is at least delay_tolerance_ms");
    h5::write_string_vector(g.id(), "message", r.message, "why a run stopped (empty when it finished)");
  }
}

void write_contents(h5::Id root, const ResultsFile& f, const ResultsFile::HistorySource& more) {
  write_root(root, f);
  write_index(root, f);
  write_samples(root, f);
  write_runs(root, f);
  h5::create_group(root, "histories");
  for (const auto& k : f.histories) write_history(root, f, k);
  if (more) {
    ResultsFile::KeptHistory k;
    while (more(k)) write_history(root, f, k);
  }
}

void write_history(h5::Id root, const ResultsFile& f, const ResultsFile::KeptHistory& k) {
  const std::string p = "histories/" + combination_group(f, k.combination) + "/sample_" + std::to_string(k.sample);
  h5::Handle g = ensure_groups(root, p);
  h5::write_attribute(g.id(), "sample", static_cast<std::int64_t>(k.sample));
  h5::write_attribute(g.id(), "reason", k.reason);
  write_history_datasets(g.id(), k.history, {k.reference_m[0], k.reference_m[1], k.reference_m[2]});
}

h5::Handle open_results(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("results file '" + path.string() + "' does not exist");
  h5::Handle file = h5::open_file_read(path);
  std::string format;
  try {
    format = h5::read_string_attribute(file.id(), "format");
  } catch (const InputError&) {
  }
  if (format == "rths-tune") {
    throw InputError("'" + path.string() + "' is a tuning file (rths tune), not a results file; its tables: rths report " +
                     path.string() + " --out DIR");
  }
  if (format != kResultsFormat) throw InputError("'" + path.string() + "' is not an rths results file");
  const auto version = h5::read_int_attribute(file.id(), "format_version");
  if (version < kOldestReadableVersion || version > kResultsFormatVersion) {
    throw InputError("'" + path.string() + "' has results format version " + std::to_string(version) +
                     "; this rths reads versions " + std::to_string(kOldestReadableVersion) + " to " +
                     std::to_string(kResultsFormatVersion));
  }
  return file;
}

}  // namespace

std::string case_group_name(const std::string& label) {
  const bool digits = !label.empty() && std::all_of(label.begin(), label.end(), [](char c) { return c >= '0' && c <= '9'; });
  return digits ? "case" + label : label;
}

void ResultsFile::allocate_runs() {
  combinations.assign(num_combinations(), {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& c : combinations) {
    c.status.assign(num_samples, kPendingStatus);
    c.criteria.assign(num_samples * kJ, nan);
    c.stop_time_s.assign(num_samples, nan);
    c.peak_force_N.assign(num_samples, nan);
    c.force_saturated.assign(num_samples, 0);
    c.force_margin.assign(num_samples, nan);
    c.peak_command_m.assign(num_samples, nan);
    c.command_margin.assign(num_samples, nan);
    c.stability_margin_per_s.assign(num_samples, nan);
    c.delay_margin_ms.assign(num_samples, nan);
    c.margin_basis.assign(num_samples, kUnknownBasis);
    c.delay_tolerance_ms.assign(num_samples, nan);
    c.delay_tolerance_capped.assign(num_samples, 0);
    c.message.assign(num_samples, "");
  }
}

void ResultsFile::store(std::size_t combination, std::uint64_t sample, const RunRecord& r) {
  if (combination >= combinations.size() || sample >= num_samples) throw std::out_of_range("run beyond the study");
  auto& comb = combinations[combination];
  comb.status[sample] = static_cast<std::int8_t>(r.status);
  std::copy(r.criteria.j.begin(), r.criteria.j.end(), comb.criteria.begin() + static_cast<long>(sample * kJ));
  comb.stop_time_s[sample] = r.stop_time_s;
  comb.peak_force_N[sample] = r.peak_force_N;
  comb.force_saturated[sample] = r.force_saturated ? 1 : 0;
  comb.force_margin[sample] = r.force_margin;
  comb.peak_command_m[sample] = r.peak_command_m;
  comb.command_margin[sample] = r.command_margin;
  comb.stability_margin_per_s[sample] = r.stability_margin_per_s;
  comb.delay_margin_ms[sample] = r.delay_margin_ms;
  comb.margin_basis[sample] = static_cast<std::int8_t>(r.margin_basis);  // kUnknown (255) is -1
  comb.delay_tolerance_ms[sample] = r.delay_tolerance_ms;
  comb.delay_tolerance_capped[sample] = r.delay_tolerance_capped ? 1 : 0;
  comb.message[sample] = r.message;
}

bool ResultsFile::has_run(std::size_t combination, std::uint64_t sample) const {
  return combinations.at(combination).status.at(sample) != kPendingStatus;
}

RunRecord ResultsFile::record(std::size_t combination, std::uint64_t sample) const {
  const auto& comb = combinations.at(combination);
  if (comb.status.at(sample) == kPendingStatus) throw std::logic_error("ResultsFile::record of a pending run");
  RunRecord r;
  r.status = static_cast<RunStatus>(comb.status[sample]);
  std::copy_n(comb.criteria.begin() + static_cast<long>(sample * kJ), kJ, r.criteria.j.begin());
  r.stop_time_s = comb.stop_time_s[sample];
  r.peak_force_N = comb.peak_force_N[sample];
  r.force_saturated = comb.force_saturated[sample] != 0;
  r.force_margin = comb.force_margin[sample];
  r.peak_command_m = comb.peak_command_m[sample];
  r.command_margin = comb.command_margin[sample];
  r.stability_margin_per_s = comb.stability_margin_per_s[sample];
  r.delay_margin_ms = comb.delay_margin_ms[sample];
  r.margin_basis = static_cast<std::uint8_t>(comb.margin_basis[sample]);
  r.delay_tolerance_ms = comb.delay_tolerance_ms[sample];
  r.delay_tolerance_capped = comb.delay_tolerance_capped[sample] != 0;
  r.message = comb.message[sample];
  return r;
}

std::span<const double> ResultsFile::criteria_of(std::size_t combination, std::uint64_t sample) const {
  return std::span<const double>(combinations.at(combination).criteria).subspan(sample * kJ, kJ);
}

bool ResultsFile::has_delay_tolerance() const {
  for (const auto& c : combinations) {
    for (std::size_t i = 0; i < c.delay_tolerance_ms.size(); ++i) {
      if (c.status[i] != kPendingStatus && !std::isnan(c.delay_tolerance_ms[i])) return true;
    }
  }
  return false;
}

void ResultsFile::require(const RunQuantity& quantity, const std::string& what) const {
  if (quantity.kind == RunQuantity::Kind::kDelayTolerance && !has_delay_tolerance()) {
    throw InputError(what + ": the runs of study '" + study_name + "' have no delay_tolerance_ms; run it with "
                     "[stability] delay_tolerance = true (docs/study-format.md)");
  }
}

std::uint64_t ResultsFile::runs_done() const {
  std::uint64_t n = 0;
  for (const auto& c : combinations) {
    for (auto s : c.status) n += s != kPendingStatus;
  }
  return n;
}

void ResultsFile::write(const std::filesystem::path& path, const HistorySource& more) const {
  h5::write_file_atomically(path, "results file", "results-tmp",
                            [&](h5::Id root) { write_contents(root, *this, more); });
}

std::pair<std::uint32_t, std::uint32_t> ResultsFile::read_shard(const std::filesystem::path& path) {
  h5::Handle file = open_results(path);
  const auto index = h5::read_int_attribute(file.id(), "shard_index");
  const auto count = h5::read_int_attribute(file.id(), "shard_count");
  if (count < 1 || count > 1'000'000 || index < 0 || index >= count) {
    throw InputError("results file '" + path.string() + "': invalid shard attributes");
  }
  return {static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(count)};
}

std::pair<std::string, std::string> ResultsFile::read_identity(const std::filesystem::path& path) {
  h5::Handle file = open_results(path);
  return {h5::read_string_attribute(file.id(), "study_hash"), h5::read_string_attribute(file.id(), "study_name")};
}

std::pair<std::int64_t, std::string> ResultsFile::read_numerics(const std::filesystem::path& path) {
  h5::Handle file = open_results(path);
  return {h5::read_int_attribute_or(file.id(), "numerics_version", kUnrecordedNumericsVersion), h5::read_string_attribute(file.id(), "rths_version")};
}

namespace {

/// The root attributes: identity, provenance, completeness, shard, sample count.
void read_root_attributes(h5::Id root, ResultsFile& f) {
  f.study_name = h5::read_string_attribute(root, "study_name");
  f.study_hash = h5::read_string_attribute(root, "study_hash");
  f.method = h5::read_string_attribute(root, "method");
  f.seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "seed"));
  f.rths_version = h5::read_string_attribute(root, "rths_version");
  f.numerics_version = h5::read_int_attribute_or(root, "numerics_version", kUnrecordedNumericsVersion);
  f.git_commit = h5::read_string_attribute(root, "git_commit");
  f.started_at = h5::read_string_attribute(root, "started_at");
  f.finished_at = h5::read_string_attribute(root, "finished_at");
  if (h5::has_attribute(root, "warnings")) {
    std::istringstream lines(h5::read_string_attribute(root, "warnings"));
    for (std::string w; std::getline(lines, w);) f.warnings.push_back(w);
  }
  f.complete = h5::read_int_attribute(root, "complete") != 0;
  f.format_version = h5::read_int_attribute(root, "format_version");
  const auto shard_index = h5::read_int_attribute(root, "shard_index");
  const auto shard_count = h5::read_int_attribute(root, "shard_count");
  if (shard_count < 1 || shard_count > 1'000'000 || shard_index < 0 || shard_index >= shard_count) {
    throw InputError("invalid shard attributes");
  }
  f.shard_index = static_cast<std::uint32_t>(shard_index);
  f.shard_count = static_cast<std::uint32_t>(shard_count);
  const auto n = h5::read_int_attribute(root, "num_samples");
  if (n < 0 || n > 100'000'000) throw InputError("num_samples out of range");
  f.num_samples = static_cast<std::uint64_t>(n);
}

/// The study text and /index: parameters, controllers, cases, motions, the design.
void read_index(h5::Id root, ResultsFile& f) {
  f.study_text = h5::read_string(root, "study");
  f.parameter_names = h5::read_string_vector(root, "index/parameters");
  f.parameter_units = h5::read_string_vector(root, "index/parameter_units");
  if (h5::exists(root, "index/parameter_symbols")) {
    f.parameter_symbols = h5::read_string_vector(root, "index/parameter_symbols");
  }
  f.parameter_distributions = h5::read_string_vector(root, "index/parameter_distributions");
  f.controllers = h5::read_string_vector(root, "index/controllers");
  f.controller_types = h5::read_string_vector(root, "index/controller_types");
  f.cases = h5::read_string_vector(root, "index/cases");
  f.motions = h5::read_string_vector(root, "index/motions");
  f.motion_intensities = h5::read_vector(root, "index/motion_intensities");
  f.design_parameters = h5::read_string_vector(root, "index/design_parameters");
  {
    h5::Handle index = h5::open_group(root, "index");
    const auto base = h5::read_int_attribute(index.id(), "saltelli_base");
    if (base < 0 || static_cast<std::uint64_t>(base) * (f.design_parameters.size() + 2) > f.num_samples) {
      throw InputError("index: saltelli_base does not fit the samples");
    }
    f.saltelli_base = static_cast<std::uint64_t>(base);
  }
  if (f.parameter_units.size() != f.parameter_names.size() || f.controller_types.size() != f.controllers.size() ||
      f.motion_intensities.size() != f.motions.size() || f.controllers.empty() || f.cases.empty() || f.motions.empty()) {
    throw InputError("inconsistent /index");
  }
}

/// /samples: the plants' parameter values (sample-major) and the nominal flags.
void read_samples(h5::Id root, ResultsFile& f) {
  f.sample_values.assign(f.num_samples * f.parameter_names.size(), 0.0);
  for (std::size_t p = 0; p < f.parameter_names.size(); ++p) {
    const auto column = h5::read_vector(root, "samples/" + f.parameter_names[p]);
    if (column.size() != f.num_samples) throw InputError("samples/" + f.parameter_names[p] + " has the wrong length");
    for (std::size_t i = 0; i < f.num_samples; ++i) f.sample_values[i * f.parameter_names.size() + p] = column[i];
  }
  f.nominal = h5::read_int8_vector(root, "samples/nominal");
  if (f.nominal.size() != f.num_samples) throw InputError("samples/nominal has the wrong length");
}

/// One combination's runs (/runs/CONTROLLER/CASE/MOTION), checked for num_samples rows; margins
/// of a file older than the format that recorded them are NaN.
void read_combination(h5::Id root, const ResultsFile& f, std::size_t c, ResultsFile::Combination& comb) {
  const std::string p = combination_path(f, c);
  std::size_t rows = 0, cols = 0;
  comb.criteria = h5::read_matrix(root, p + "/J", rows, cols);
  comb.status = h5::read_int8_vector(root, p + "/status");
  comb.stop_time_s = h5::read_vector(root, p + "/stop_time");
  comb.peak_force_N = h5::read_vector(root, p + "/peak_force");
  comb.force_saturated = h5::read_int8_vector(root, p + "/force_saturated");
  comb.message = h5::read_string_vector(root, p + "/message");
  if (f.format_version >= kFirstVersionWithMargins) {
    comb.force_margin = h5::read_vector(root, p + "/force_margin");
    comb.peak_command_m = h5::read_vector(root, p + "/peak_command");
    comb.command_margin = h5::read_vector(root, p + "/command_margin");
  } else {
    for (auto* v : {&comb.force_margin, &comb.peak_command_m, &comb.command_margin}) {
      v->assign(f.num_samples, std::numeric_limits<double>::quiet_NaN());
    }
  }
  if (f.format_version >= kFirstVersionWithStability) {
    comb.stability_margin_per_s = h5::read_vector(root, p + "/stability_margin");
    comb.delay_margin_ms = h5::read_vector(root, p + "/delay_margin_ms");
  } else {
    comb.stability_margin_per_s.assign(f.num_samples, std::numeric_limits<double>::quiet_NaN());
    comb.delay_margin_ms.assign(f.num_samples, std::numeric_limits<double>::quiet_NaN());
  }
  if (f.format_version >= kFirstVersionWithTolerance) {
    comb.margin_basis = h5::read_int8_vector(root, p + "/margin_basis");
    comb.delay_tolerance_ms = h5::read_vector(root, p + "/delay_tolerance_ms");
    comb.delay_tolerance_capped = h5::read_int8_vector(root, p + "/delay_tolerance_capped");
  } else {
    comb.margin_basis.assign(f.num_samples, kUnknownBasis);
    comb.delay_tolerance_ms.assign(f.num_samples, std::numeric_limits<double>::quiet_NaN());
    comb.delay_tolerance_capped.assign(f.num_samples, 0);
  }
  if (comb.force_margin.size() != f.num_samples || comb.peak_command_m.size() != f.num_samples ||
      comb.command_margin.size() != f.num_samples || comb.stability_margin_per_s.size() != f.num_samples ||
      comb.delay_margin_ms.size() != f.num_samples || comb.margin_basis.size() != f.num_samples ||
      comb.delay_tolerance_ms.size() != f.num_samples || comb.delay_tolerance_capped.size() != f.num_samples) {
    throw InputError(p + ": margin datasets do not have num_samples rows");
  }
  if (rows != f.num_samples || cols != kJ || comb.status.size() != f.num_samples ||
      comb.stop_time_s.size() != f.num_samples || comb.peak_force_N.size() != f.num_samples ||
      comb.force_saturated.size() != f.num_samples || comb.message.size() != f.num_samples) {
    throw InputError(p + ": datasets do not have num_samples rows");
  }
  for (auto s : comb.status) {
    if (s < kPendingStatus || s > static_cast<std::int8_t>(RunStatus::kError)) throw InputError(p + "/status: invalid code");
  }
}

}  // namespace

ResultsFile ResultsFile::read(const std::filesystem::path& path) {
  h5::Handle file = open_results(path);
  const h5::Id root = file.id();
  ResultsFile f;
  try {
    read_root_attributes(root, f);
    read_index(root, f);
    read_samples(root, f);
    f.combinations.resize(f.num_combinations());
    for (std::size_t c = 0; c < f.combinations.size(); ++c) read_combination(root, f, c, f.combinations[c]);
  } catch (const InputError& e) {
    throw InputError("results file '" + path.string() + "': " + e.what());
  }
  return f;
}

}  // namespace rths
