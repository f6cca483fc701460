#include "rths/tune/tune_file.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

#include "rths/error.hpp"
#include "rths/io/hdf5_file.hpp"

namespace rths {
namespace {

constexpr const char* kTuneFormat = "rths-tune";
/// 2: constraints, violations, validation margins and subset simulation; 1 still reads.
constexpr std::int64_t kTuneFormatVersion = 2;
constexpr const char* kStatusMeaning = "0 ok, 1 force_limit, 2 diverged, 3 error";

/// statistics/<name>: rows × 9 matrices, one per recorded statistic, one row per entry of `rows`.
void write_statistics(h5::Id parent, const std::vector<const CriteriaStatistics*>& rows) {
  h5::Handle g = h5::create_group(parent, "statistics");
  for (std::size_t k = 0; k < kRecordedStatistics; ++k) {
    const Statistic& stat = recorded_statistics()[k];
    std::vector<double> m;
    for (const auto* r : rows) m.insert(m.end(), r->values[k].begin(), r->values[k].end());
    h5::write_matrix(g.id(), stat.name(), m, rows.size(), kNumCriteria, "as " + criteria_span_text(),
                     stat.description() + " of " + criteria_span_text() + " over the runs that finished ok");
  }
}

std::vector<CriteriaStatistics> read_statistics(h5::Id parent, std::size_t count) {
  std::vector<CriteriaStatistics> out(count);
  h5::Handle g = h5::open_group(parent, "statistics");
  for (std::size_t k = 0; k < kRecordedStatistics; ++k) {
    const std::string name = recorded_statistics()[k].name();
    std::size_t rows = 0, cols = 0;
    const auto m = h5::read_matrix(g.id(), name, rows, cols);
    if (rows != count || cols != kNumCriteria) throw InputError("statistics/" + name + " has the wrong shape");
    for (std::size_t r = 0; r < rows; ++r) std::copy_n(m.begin() + static_cast<long>(r * cols), cols, out[r].values[k].begin());
  }
  return out;
}

/// A validation entry's subset simulation, as attributes of its group (NaN and 0 when not run).
void write_validation_reliability(h5::Id g, const ValidationReliability& r) {
  h5::write_attribute(g, "failure_estimated", std::int64_t{r.estimated ? 1 : 0});
  h5::write_attribute(g, "failure_probability", r.probability);
  h5::write_attribute(g, "failure_cov", r.cov);
  h5::write_attribute(g, "failure_bound", r.bound);
  h5::write_attribute(g, "failure_plants", static_cast<std::int64_t>(r.plants));
  h5::write_attribute(g, "failure_levels", static_cast<std::int64_t>(r.levels));
  h5::write_attribute(g, "failure_converged", std::int64_t{r.converged ? 1 : 0});
}

ValidationReliability read_validation_reliability(h5::Id g) {
  ValidationReliability r;
  r.estimated = h5::read_int_attribute(g, "failure_estimated") != 0;
  r.probability = h5::read_double_attribute(g, "failure_probability");
  r.cov = h5::read_double_attribute(g, "failure_cov");
  r.bound = h5::read_double_attribute(g, "failure_bound");
  r.plants = static_cast<std::uint64_t>(h5::read_int_attribute(g, "failure_plants"));
  r.levels = static_cast<std::uint32_t>(h5::read_int_attribute(g, "failure_levels"));
  r.converged = h5::read_int_attribute(g, "failure_converged") != 0;
  return r;
}

/// The root attributes and the study-level datasets: what was tuned, how, by which rths.
void write_identity(h5::Id root, const TuneFile& f) {
  h5::write_attribute(root, "format", std::string(kTuneFormat));
  h5::write_attribute(root, "format_version", kTuneFormatVersion);
  h5::write_attribute(root, "study_name", f.study_name);
  h5::write_attribute(root, "study_hash", f.study_hash);
  h5::write_attribute(root, "controller", f.controller);
  h5::write_attribute(root, "objective", f.objective);
  h5::write_attribute(root, "budget", static_cast<std::int64_t>(f.budget));
  h5::write_attribute(root, "seed", static_cast<std::int64_t>(f.seed));
  h5::write_attribute(root, "algorithm", f.algorithm);
  h5::write_attribute(root, "global_share", f.global_share);
  h5::write_attribute(root, "samples", static_cast<std::int64_t>(f.samples));
  h5::write_attribute(root, "validation_samples", static_cast<std::int64_t>(f.validation_samples));
  h5::write_attribute(root, "validation_seed", static_cast<std::int64_t>(f.validation_seed));
  h5::write_attribute(root, "rths_version", f.rths_version);
  h5::write_attribute(root, "numerics_version", f.numerics_version);
  h5::write_attribute(root, "git_commit", f.git_commit);
  h5::write_attribute(root, "created_utc", f.created_utc);
  h5::write_attribute(root, "seconds", f.seconds);
  h5::write_attribute(root, "best_evaluation", static_cast<std::int64_t>(f.best));
  h5::write_string(root, "study_text", f.study_text);
  h5::write_string_vector(root, "cases", f.cases, "case labels of the study");
  h5::write_string_vector(root, "motions", f.motions, "motion labels of the study");
  h5::write_string_vector(root, "constraints", f.constraints, "the [tune] constraints, in order");
  h5::write_string_vector(root, "validation_failure", f.validation_failure,
                          "failure events of the validation's subset simulation (empty: not run)");
  h5::write_attribute(root, "validation_samples_per_level", static_cast<std::int64_t>(f.validation_samples_per_level));
  h5::write_attribute(root, "validation_conditional_probability", f.validation_conditional_probability);
  h5::write_attribute(root, "validation_max_levels", static_cast<std::int64_t>(f.validation_max_levels));
  h5::write_attribute(root, "validation_reliability_seed", static_cast<std::int64_t>(f.validation_reliability_seed));
}

/// /parameters: the searched parameters, their bounds, scales and start values.
void write_parameters(h5::Id root, const TuneFile& f) {
  h5::Handle g = h5::create_group(root, "parameters");
  h5::write_string_vector(g.id(), "names", f.parameter_names, "the tuned controller's parameters searched");
  h5::write_vector(g.id(), "lower", f.lower, "parameter units", "lower bounds");
  h5::write_vector(g.id(), "upper", f.upper, "parameter units", "upper bounds");
  h5::write_vector(g.id(), "original", f.original, "parameter units", "the study entry's values (the start point)");
  std::vector<std::int8_t> log(f.log_scale.begin(), f.log_scale.end());
  h5::write_int8_vector(g.id(), "log", log, "1 if searched on a log scale");
}

/// /evaluations: one row per evaluation, and /best.
void write_evaluations(h5::Id root, const TuneFile& f) {
  h5::Handle g = h5::create_group(root, "evaluations");
  const std::size_t n = f.evaluations.size(), p = f.parameter_names.size();
  const std::size_t k = f.constraints.size();
  std::vector<double> x, objective, constraint_values, violation;
  std::vector<std::int8_t> feasible, stage;
  std::vector<std::int64_t> runs, not_ok;
  std::vector<const CriteriaStatistics*> stats;
  for (const auto& e : f.evaluations) {
    x.insert(x.end(), e.parameters.begin(), e.parameters.end());
    objective.push_back(e.objective);
    constraint_values.insert(constraint_values.end(), e.constraint_values.begin(), e.constraint_values.end());
    violation.push_back(e.violation);
    feasible.push_back(e.feasible ? 1 : 0);
    stage.push_back(static_cast<std::int8_t>(e.stage));
    runs.push_back(static_cast<std::int64_t>(e.runs));
    not_ok.push_back(static_cast<std::int64_t>(e.runs_not_ok));
    stats.push_back(&e.statistics);
  }
  h5::write_matrix(g.id(), "parameters", x, n, p, "parameter units", "evaluations x parameters (parameters/names)");
  h5::write_vector(g.id(), "objective", objective, "as the objective",
                   "the objective over the runs that finished ok (all of them when feasible)");
  h5::write_int8_vector(g.id(), "feasible", feasible, "1 if every run finished ok and every constraint is met");
  h5::write_matrix(g.id(), "constraint_values", constraint_values, n, k, "as each constraint's quantity",
                   "evaluations x constraints (/constraints): each constraint's statistic over the runs");
  h5::write_vector(g.id(), "violation", violation, "1",
                   "share of runs not ok + each constraint's miss in units of its bound; 0 when feasible");
  h5::write_int8_vector(g.id(), "stage", stage, "0 global, 1 local optimiser stage");
  h5::write_int64_vector(g.id(), "runs", runs, "runs of the evaluation");
  h5::write_int64_vector(g.id(), "runs_not_ok", not_ok, "runs that reached the force limit, diverged or failed");
  write_statistics(g.id(), stats);
}

/// /validation: each controller checked on the fresh plants, its runs and statistics.
void write_validation(h5::Id root, const TuneFile& f) {
  h5::Handle v = h5::create_group(root, "validation");
  std::vector<std::string> labels;
  for (const auto& e : f.validation) labels.push_back(e.label);
  h5::write_string_vector(v.id(), "labels", labels, "the controllers checked on the validation plants, in order");
  for (const auto& e : f.validation) {
    h5::Handle g = h5::create_group(v.id(), e.label);
    h5::write_attribute(g.id(), "role", e.role);
    h5::write_attribute(g.id(), "objective", e.objective);
    h5::write_attribute(g.id(), "feasible", std::int64_t{e.feasible ? 1 : 0});
    h5::write_attribute(g.id(), "runs", static_cast<std::int64_t>(e.runs));
    h5::write_attribute(g.id(), "runs_not_ok", static_cast<std::int64_t>(e.runs_not_ok));
    h5::write_attribute(g.id(), "plants", static_cast<std::int64_t>(e.plants));
    h5::write_attribute(g.id(), "plants_not_ok", static_cast<std::int64_t>(e.plants_not_ok));
    h5::write_attribute(g.id(), "plants_not_ok_upper95", e.plants_not_ok_upper95);
    h5::write_attribute(g.id(), "violation", e.violation);
    h5::write_vector(g.id(), "constraint_values", e.constraint_values, "as each constraint's quantity",
                     "each constraint's statistic over the validation runs");
    write_validation_reliability(g.id(), e.reliability);
    h5::write_vector(g.id(), "parameters", e.parameters, "parameter units", "values of parameters/names (empty for others)");
    std::vector<double> criteria, force_margin, command_margin;
    std::vector<std::int8_t> status;
    for (const auto& r : e.run_records) {
      criteria.insert(criteria.end(), r.criteria.j.begin(), r.criteria.j.end());
      status.push_back(static_cast<std::int8_t>(r.status));
      force_margin.push_back(r.force_margin);
      command_margin.push_back(r.command_margin);
    }
    h5::write_vector(g.id(), "force_margin", force_margin, "1", "each run's force margin (docs/model.md 9)");
    h5::write_vector(g.id(), "command_margin", command_margin, "1", "each run's command margin (docs/model.md 9)");
    h5::write_matrix(g.id(), "criteria", criteria, e.run_records.size(), kNumCriteria, criteria_units_text(),
                     "runs x " + criteria_span_text() + "; run (case * motions + motion) * validation_samples + sample");
    h5::write_int8_vector(g.id(), "status", status, kStatusMeaning);
    write_statistics(g.id(), {&e.statistics});
  }
}

void write_contents(h5::Id root, const TuneFile& f) {
  write_identity(root, f);
  write_parameters(root, f);
  write_evaluations(root, f);
  if (!f.evaluations.empty()) {
    h5::Handle g = h5::create_group(root, "best");
    const auto& b = f.best_evaluation();
    h5::write_attribute(g.id(), "evaluation", static_cast<std::int64_t>(f.best));
    h5::write_attribute(g.id(), "objective", b.objective);
    h5::write_attribute(g.id(), "feasible", std::int64_t{b.feasible ? 1 : 0});
    h5::write_vector(g.id(), "parameters", b.parameters, "parameter units", "the best evaluation's parameters");
  }
  write_validation(root, f);
}

}  // namespace

std::uint64_t TuneFile::infeasible_count() const {
  return static_cast<std::uint64_t>(
      std::count_if(evaluations.begin(), evaluations.end(), [](const TuneEvaluation& e) { return !e.feasible; }));
}

bool better_evaluation(const TuneEvaluation& a, const TuneEvaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible && a.violation != b.violation) return a.violation < b.violation;
  if (std::isnan(b.objective)) return !std::isnan(a.objective);
  return a.objective < b.objective;
}

std::size_t best_evaluation_index(const std::vector<TuneEvaluation>& evaluations) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < evaluations.size(); ++i) {
    if (better_evaluation(evaluations[i], evaluations[best])) best = i;  // ties: the earlier one
  }
  return best;
}

void TuneFile::write(const std::filesystem::path& path) const {
  h5::write_file_atomically(path, "tuning file", "tune-tmp", [&](h5::Id root) { write_contents(root, *this); });
}

bool TuneFile::is_tune_file(const std::filesystem::path& path) {
  return h5::file_format(path) == kTuneFormat;
}

namespace {

/// The root attributes and datasets: what was tuned, how, by which rths.
void read_identity(h5::Id root, TuneFile& f) {
  f.study_name = h5::read_string_attribute(root, "study_name");
  f.study_hash = h5::read_string_attribute(root, "study_hash");
  f.controller = h5::read_string_attribute(root, "controller");
  f.objective = h5::read_string_attribute(root, "objective");
  f.budget = static_cast<std::uint64_t>(h5::read_int_attribute(root, "budget"));
  f.seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "seed"));
  f.algorithm = h5::read_string_attribute(root, "algorithm");
  f.global_share = h5::read_double_attribute(root, "global_share");
  f.samples = static_cast<std::uint64_t>(h5::read_int_attribute(root, "samples"));
  f.validation_samples = static_cast<std::uint64_t>(h5::read_int_attribute(root, "validation_samples"));
  f.validation_seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "validation_seed"));
  f.rths_version = h5::read_string_attribute(root, "rths_version");
  f.numerics_version = h5::read_int_attribute_or(root, "numerics_version", kUnrecordedNumericsVersion);
  f.git_commit = h5::read_string_attribute(root, "git_commit");
  f.created_utc = h5::read_string_attribute(root, "created_utc");
  f.seconds = h5::read_double_attribute(root, "seconds");
  f.best = static_cast<std::size_t>(h5::read_int_attribute(root, "best_evaluation"));
  f.study_text = h5::read_string(root, "study_text");
  f.cases = h5::read_string_vector(root, "cases");
  f.motions = h5::read_string_vector(root, "motions");
  if (f.format_version >= 2) {
    f.constraints = h5::read_string_vector(root, "constraints");
    f.validation_failure = h5::read_string_vector(root, "validation_failure");
    f.validation_samples_per_level = static_cast<std::uint64_t>(h5::read_int_attribute(root, "validation_samples_per_level"));
    f.validation_conditional_probability = h5::read_double_attribute(root, "validation_conditional_probability");
    f.validation_max_levels = static_cast<std::uint32_t>(h5::read_int_attribute(root, "validation_max_levels"));
    f.validation_reliability_seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "validation_reliability_seed"));
  }
}

/// /parameters: the searched parameters, their bounds, scales and original values.
void read_searched_parameters(h5::Id root, TuneFile& f) {
  h5::Handle g = h5::open_group(root, "parameters");
  f.parameter_names = h5::read_string_vector(g.id(), "names");
  f.lower = h5::read_vector(g.id(), "lower");
  f.upper = h5::read_vector(g.id(), "upper");
  f.original = h5::read_vector(g.id(), "original");
  for (auto l : h5::read_int8_vector(g.id(), "log")) f.log_scale.push_back(l != 0);
}

/// /evaluations: every evaluated parameter set, in order.
void read_evaluations(h5::Id root, TuneFile& f) {
  const std::size_t p = f.parameter_names.size();
  h5::Handle g = h5::open_group(root, "evaluations");
  std::size_t rows = 0, cols = 0;
  const auto x = h5::read_matrix(g.id(), "parameters", rows, cols);
  const auto objective = h5::read_vector(g.id(), "objective");
  const auto feasible = h5::read_int8_vector(g.id(), "feasible");
  const auto stage = h5::read_int8_vector(g.id(), "stage");
  const auto runs = h5::read_int64_vector(g.id(), "runs");
  const auto not_ok = h5::read_int64_vector(g.id(), "runs_not_ok");
  if ((rows != 0 && cols != p) || objective.size() != rows || feasible.size() != rows || stage.size() != rows ||
      runs.size() != rows || not_ok.size() != rows) {
    throw InputError("the evaluations' datasets disagree in size");
  }
  const auto stats = read_statistics(g.id(), rows);
  const std::size_t k = f.constraints.size();
  std::vector<double> constraint_values, violation;
  if (f.format_version >= 2) {
    std::size_t crows = 0, ccols = 0;
    constraint_values = h5::read_matrix(g.id(), "constraint_values", crows, ccols);
    violation = h5::read_vector(g.id(), "violation");
    if (crows != rows || ccols != k || violation.size() != rows) {
      throw InputError("the evaluations' constraint datasets disagree in size");
    }
  }
  for (std::size_t i = 0; i < rows; ++i) {
    TuneEvaluation e;
    e.index = static_cast<std::uint32_t>(i);
    e.stage = static_cast<std::uint8_t>(stage[i]);
    e.parameters.assign(x.begin() + static_cast<long>(i * p), x.begin() + static_cast<long>((i + 1) * p));
    e.objective = objective[i];
    e.feasible = feasible[i] != 0;
    e.runs = static_cast<std::uint64_t>(runs[i]);
    e.runs_not_ok = static_cast<std::uint64_t>(not_ok[i]);
    if (f.format_version >= 2) {
      e.constraint_values.assign(constraint_values.begin() + static_cast<long>(i * k),
                                 constraint_values.begin() + static_cast<long>((i + 1) * k));
      e.violation = violation[i];
    } else {  // version 1 had no constraints: the violation is the share of runs not ok
      e.violation = e.runs ? static_cast<double>(e.runs_not_ok) / static_cast<double>(e.runs) : 0.0;
    }
    e.statistics = stats[i];
    f.evaluations.push_back(std::move(e));
  }
}

/// /validation: the original and the tuned entry (and the study's others) on fresh plants.
void read_validation(h5::Id root, TuneFile& f) {
  h5::Handle v = h5::open_group(root, "validation");
  for (const auto& label : h5::read_string_vector(v.id(), "labels")) {
    h5::Handle g = h5::open_group(v.id(), label);
    TuneValidation e;
    e.label = label;
    e.role = h5::read_string_attribute(g.id(), "role");
    e.objective = h5::read_double_attribute(g.id(), "objective");
    e.feasible = h5::read_int_attribute(g.id(), "feasible") != 0;
    e.runs = static_cast<std::uint64_t>(h5::read_int_attribute(g.id(), "runs"));
    e.runs_not_ok = static_cast<std::uint64_t>(h5::read_int_attribute(g.id(), "runs_not_ok"));
    e.plants = static_cast<std::uint64_t>(h5::read_int_attribute(g.id(), "plants"));
    e.plants_not_ok = static_cast<std::uint64_t>(h5::read_int_attribute(g.id(), "plants_not_ok"));
    e.plants_not_ok_upper95 = h5::read_double_attribute(g.id(), "plants_not_ok_upper95");
    e.parameters = h5::read_vector(g.id(), "parameters");
    std::vector<double> force_margin, command_margin;
    if (f.format_version >= 2) {
      e.violation = h5::read_double_attribute(g.id(), "violation");
      e.constraint_values = h5::read_vector(g.id(), "constraint_values");
      e.reliability = read_validation_reliability(g.id());
      force_margin = h5::read_vector(g.id(), "force_margin");
      command_margin = h5::read_vector(g.id(), "command_margin");
    }
    std::size_t rows = 0, cols = 0;
    const auto criteria = h5::read_matrix(g.id(), "criteria", rows, cols);
    const auto status = h5::read_int8_vector(g.id(), "status");
    if (status.size() != rows || (rows && cols != kNumCriteria) ||
        (f.format_version >= 2 && (force_margin.size() != rows || command_margin.size() != rows))) {
      throw InputError("validation '" + label + "' is inconsistent");
    }
    for (std::size_t r = 0; r < rows; ++r) {
      RunRecord rec;
      if (status[r] < 0 || status[r] > static_cast<std::int8_t>(RunStatus::kError)) {
        throw InputError("validation '" + label + "' has an unknown run status");
      }
      rec.status = static_cast<RunStatus>(status[r]);
      std::copy_n(criteria.begin() + static_cast<long>(r * cols), cols, rec.criteria.j.begin());
      const double nan = CriteriaStatistics::kNaN;
      rec.force_margin = force_margin.empty() ? nan : force_margin[r];
      rec.command_margin = command_margin.empty() ? nan : command_margin[r];
      e.run_records.push_back(std::move(rec));
    }
    e.statistics = read_statistics(g.id(), 1).front();
    f.validation.push_back(std::move(e));
  }
}

}  // namespace

TuneFile TuneFile::read(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("tuning file '" + path.string() + "' does not exist");
  h5::Handle file = h5::open_file_read(path);
  const h5::Id root = file.id();
  std::string format;
  try {
    format = h5::read_string_attribute(root, "format");
  } catch (const InputError&) {
  }
  if (format != kTuneFormat) throw InputError("'" + path.string() + "' is not an rths tuning file");
  const std::int64_t version = h5::read_int_attribute(root, "format_version");
  if (version < 1 || version > kTuneFormatVersion) {
    throw InputError("'" + path.string() + "' has tuning format version " + std::to_string(version) +
                     "; this rths reads versions 1 and 2");
  }
  try {
    TuneFile f;
    f.format_version = version;
    read_identity(root, f);
    read_searched_parameters(root, f);
    read_evaluations(root, f);
    if (!f.evaluations.empty() && f.best >= f.evaluations.size()) throw InputError("best_evaluation out of range");
    read_validation(root, f);
    return f;
  } catch (const InputError& e) {
    throw InputError("tuning file '" + path.string() + "': " + e.what());
  }
}

}  // namespace rths
