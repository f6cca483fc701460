#include "rths/tune/tuner.hpp"

#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cctype>
#include <ctime>
#include <exception>
#include <fmt/core.h>
#include <map>
#include <nlopt.hpp>
#include <span>
#include <sstream>
#include <thread>

#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"
#include "rths/reliability/engine_limit_state.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/tune/tune_journal.hpp"
#include "rths/numerics/lanes.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/stats/statistics.hpp"
#include "rths/version.hpp"
#include "util/toml_text.hpp"
#include "util/utc_time.hpp"
#include "util/available_cpus.hpp"

namespace rths {
namespace {

using Clock = std::chrono::steady_clock;

/// What the optimiser sees for an infeasible set: above any feasible objective it will meet in
/// practice, times 1 + the set's violation (share of runs not ok plus the constraints' misses),
/// so that it still points towards feasibility. (The ranking of TuneFile::best does not rely on
/// it: feasible sets always rank first.)
constexpr double kInfeasiblePenalty = 1e9;


/// Every run of one controller entry of a campaign, simulated in batches of consecutive samples
/// on a TBB arena; results in run-index order: (case · M + motion) · S + sample.
class RunSet {
 public:
  RunSet(const Campaign& campaign, std::uint32_t controller) : campaign_(campaign) {
    const RunIndex& runs = campaign.runs();
    const std::uint64_t samples = runs.num_samples();
    for (std::uint32_t c = 0; c < campaign.study().cases.size(); ++c) {
      for (std::uint32_t m = 0; m < campaign.study().motions.size(); ++m) {
        for (std::uint64_t s = 0; s < samples; s += kBatchLanes) {
          Batch b;
          b.first = keys_.size();
          for (std::uint64_t i = s; i < std::min<std::uint64_t>(s + kBatchLanes, samples); ++i) {
            keys_.push_back(RunKey{i, controller, c, m});
          }
          b.count = keys_.size() - b.first;
          batches_.push_back(b);
        }
      }
    }
  }

  std::size_t size() const { return keys_.size(); }

  /// On the calling TBB context (run it inside an arena to bound the threads).
  std::vector<RunRecord> run(const Controller& controller) const {
    std::vector<RunRecord> out(keys_.size());
    tbb::parallel_for_each(batches_.begin(), batches_.end(), [&](const Batch& b) {
      const auto results = campaign_.run_batch(std::span<const RunKey>(keys_.data() + b.first, b.count), controller);
      for (std::size_t i = 0; i < b.count; ++i) out[b.first + i] = results[i];
    });
    return out;
  }

 private:
  struct Batch {
    std::size_t first = 0, count = 0;
  };
  const Campaign& campaign_;
  std::vector<RunKey> keys_;
  std::vector<Batch> batches_;
};

/// What an evaluation and a validation entry both record of a set of runs.
struct RunsSummary {
  std::uint64_t runs = 0, runs_not_ok = 0;
  bool feasible = false;  ///< every run ok and every constraint met
  /// The objective over the runs that finished ok (NaN if none).
  double objective = CriteriaStatistics::kNaN;
  std::vector<double> constraint_values;
  double violation = 0.0;  ///< share of runs not ok + the constraints' violations
  CriteriaStatistics statistics;
};

RunsSummary summarize(const TuneSpec& t, const std::vector<RunRecord>& runs) {
  RunsSummary s;
  s.runs = runs.size();
  std::vector<Criteria> ok;
  for (const auto& r : runs) {
    if (r.status == RunStatus::kOk) ok.push_back(r.criteria);
    else ++s.runs_not_ok;
  }
  if (!ok.empty()) s.objective = t.objective.evaluate(ok);
  s.statistics = criteria_statistics(runs);
  s.feasible = s.runs_not_ok == 0;
  s.violation = s.runs ? static_cast<double>(s.runs_not_ok) / static_cast<double>(s.runs) : 0.0;
  for (const auto& c : t.constraints) {
    const double value = c.value(runs);
    const double miss = c.violation(value);
    s.constraint_values.push_back(value);
    s.violation += miss;
    if (miss > 0.0) s.feasible = false;
  }
  return s;
}

template <class Record>
void record_summary(const RunsSummary& s, Record& r) {
  r.runs = s.runs;
  r.runs_not_ok = s.runs_not_ok;
  r.feasible = s.feasible;
  r.objective = s.objective;
  r.constraint_values = s.constraint_values;
  r.violation = s.violation;
  r.statistics = s.statistics;
}

/// Maps the optimiser's unit cube to the parameters and back (log or linear per parameter).
class Scaling {
 public:
  explicit Scaling(const std::vector<TuneParameter>& p) : p_(p) {}
  std::vector<double> parameters(const std::vector<double>& u) const {
    std::vector<double> x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      const auto& q = p_[i];
      const double t = std::clamp(u[i], 0.0, 1.0);
      const double v = q.log ? std::exp(std::log(q.lower) + t * (std::log(q.upper) - std::log(q.lower)))
                             : q.lower + t * (q.upper - q.lower);
      x[i] = std::clamp(v, q.lower, q.upper);  // bounds hold whatever the rounding
    }
    return x;
  }
  std::vector<double> unit(const std::vector<double>& x) const {
    std::vector<double> u(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto& q = p_[i];
      const double v = std::clamp(x[i], q.lower, q.upper);
      u[i] = q.log ? (std::log(v) - std::log(q.lower)) / (std::log(q.upper) - std::log(q.lower))
                   : (v - q.lower) / (q.upper - q.lower);
      u[i] = std::clamp(u[i], 0.0, 1.0);
    }
    return u;
  }

 private:
  const std::vector<TuneParameter>& p_;
};

/// The study entry's value of each tuned parameter: as given, else the type's default, else (a
/// plug-in's parameter not given) the middle of the bounds.
std::vector<double> original_values(const Study& study) {
  const TuneSpec& t = *study.tune;
  const ControllerEntry& e = study.controllers.at(t.controller_index);
  const ControllerType* type = e.spec.plugin.empty() ? find_controller_type(e.spec.type) : nullptr;
  std::vector<double> out;
  for (const auto& p : t.parameters) {
    if (const auto* v = e.spec.parameters.value(p.name)) {
      if (const auto* d = std::get_if<double>(v)) {
        out.push_back(*d);
        continue;
      }
      if (const auto* i = std::get_if<long long>(v)) {
        out.push_back(static_cast<double>(*i));
        continue;
      }
    }
    const ParameterInfo* info = type ? type->parameters.find(p.name) : nullptr;
    const double* d = info ? std::get_if<double>(&info->default_value) : nullptr;
    out.push_back(d ? *d : 0.5 * (p.lower + p.upper));
  }
  return out;
}

/// Drives NLopt over the unit cube; each new parameter set is simulated (or taken from the
/// journal when resuming), recorded and shown.
class Search {
 public:
  Search(const Study& study, const Campaign& campaign, tbb::task_arena& arena, TuneJournal& journal,
         std::vector<TuneEvaluation> journaled, ProgressDisplay& progress)
      : spec_(*study.tune), scaling_(spec_.parameters), campaign_(campaign), arena_(arena), journal_(journal),
        journaled_(std::move(journaled)), progress_(progress) {}

  std::vector<TuneEvaluation> run(const std::vector<double>& start) {
    const std::uint64_t budget = spec_.budget;
    std::vector<double> u = scaling_.unit(start);
    if (!spec_.global_algorithm.empty()) {
      const std::uint64_t global =
          spec_.local_algorithm.empty()
              ? budget
              : std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::llround(spec_.global_share * static_cast<double>(budget))),
                                          1, budget);
      stage(global_algorithm(spec_.global_algorithm), 0, global, u, 0.0);
    }
    if (!spec_.local_algorithm.empty() && evaluations_.size() < budget) {
      if (!evaluations_.empty()) u = scaling_.unit(evaluations_[best_].parameters);
      stage(local_algorithm(spec_.local_algorithm), 1, budget, u, 0.1);
    }
    if (evaluations_.empty()) throw std::runtime_error("rths tune: the optimiser evaluated nothing");
    return std::move(evaluations_);
  }

  std::uint64_t resumed() const { return resumed_; }

 private:
  static nlopt::algorithm global_algorithm(const std::string& name) {
    if (name == "direct-l") return nlopt::GN_DIRECT_L;
    if (name == "isres") return nlopt::GN_ISRES;
    return nlopt::GN_CRS2_LM;
  }
  static nlopt::algorithm local_algorithm(const std::string& name) {
    if (name == "cobyla") return nlopt::LN_COBYLA;
    if (name == "neldermead") return nlopt::LN_NELDERMEAD;
    return nlopt::LN_BOBYQA;
  }

  /// One optimiser stage, until `limit` evaluations in all (or the optimiser converged).
  void stage(nlopt::algorithm algorithm, std::uint8_t stage, std::uint64_t limit, std::vector<double>& u,
             double initial_step) {
    const unsigned n = static_cast<unsigned>(u.size());
    nlopt::opt opt(algorithm, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    // NLopt counts repeated points too; value() stops the stage at `limit` new evaluations.
    opt.set_maxeval(static_cast<int>(std::min<std::uint64_t>(2 * (limit - evaluations_.size()) + 16, 1u << 30)));
    if (initial_step > 0) {
      opt.set_initial_step(initial_step);
      opt.set_xtol_abs(1e-6);
    }
    nlopt::srand(spec_.seed + stage);  // NLopt's random generator: the only randomness of the search
    stage_ = stage;
    limit_ = limit;
    opt_ = &opt;
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* self) {
          auto* s = static_cast<Search*>(self);
          return s->value(std::vector<double>(x, x + s->spec_.parameters.size()));
        },
        this);
    double f = 0.0;
    try {
      opt.optimize(u, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {  // converged as far as rounding allows
    } catch (const std::runtime_error&) {
      if (!error_) throw;
    }
    opt_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  /// The value NLopt minimises at unit-cube point u.
  double value(const std::vector<double>& u) {
    if (error_ || evaluations_.size() >= limit_) {
      opt_->force_stop();
      return 2 * kInfeasiblePenalty;
    }
    try {
      const std::vector<double> x = scaling_.parameters(u);
      auto it = seen_.find(x);
      const TuneEvaluation& e = it != seen_.end() ? evaluations_[it->second] : evaluate(x);
      if (!e.feasible || !std::isfinite(e.objective)) {
        return kInfeasiblePenalty * (1.0 + e.violation);
      }
      return e.objective;
    } catch (...) {
      error_ = std::current_exception();
      opt_->force_stop();
      return 2 * kInfeasiblePenalty;
    }
  }

  const TuneEvaluation& evaluate(const std::vector<double>& x) {
    const std::size_t index = evaluations_.size();
    TuneEvaluation e;
    if (index < journaled_.size()) {  // resuming: the optimiser retraces its path
      e = journaled_[index];
      if (e.stage != stage_ || e.parameters.size() != x.size() ||
          std::memcmp(e.parameters.data(), x.data(), x.size() * sizeof(double)) != 0) {
        throw InputError(fmt::format("the tuning journal's evaluation {} is not the one the optimiser asks for now (was "
                                     "it written by another rths version?); use --overwrite to start again",
                                     index));
      }
      ++resumed_;
    } else {
      arena_.execute([&] { e = evaluate_parameters(campaign_, x); });
      e.index = static_cast<std::uint32_t>(index);
      e.stage = stage_;
      journal_.append(e);
      ++simulated_;
    }
    evaluations_.push_back(std::move(e));
    seen_[x] = index;
    if (index == 0 || better_evaluation(evaluations_[index], evaluations_[best_])) best_ = index;
    const TuneEvaluation& best = evaluations_[best_];
    progress_.update(simulated_, false,
                     best.feasible ? fmt::format("best {:.6g}", best.objective) : std::string("no feasible set yet"));
    return evaluations_.back();
  }

  const TuneSpec& spec_;
  Scaling scaling_;
  const Campaign& campaign_;
  tbb::task_arena& arena_;
  TuneJournal& journal_;
  std::vector<TuneEvaluation> journaled_;
  ProgressDisplay& progress_;
  std::vector<TuneEvaluation> evaluations_;
  std::map<std::vector<double>, std::size_t> seen_;
  std::size_t best_ = 0;  ///< best_evaluation_index(evaluations_), kept as evaluations come
  std::uint8_t stage_ = 0;
  std::uint64_t limit_ = 0, simulated_ = 0, resumed_ = 0;
  nlopt::opt* opt_ = nullptr;
  std::exception_ptr error_;
};

/// The validation's subset simulation of one entry: P_f of a plant failing in any of the
/// campaign's cases and motions.
ValidationReliability validation_failure_probability(const Campaign& campaign, std::uint32_t controller,
                                                     const ReliabilitySpec& spec, tbb::task_arena& arena) {
  ValidationReliability out;
  EngineLimitState engine(campaign, controller, every_scenario(campaign.study()), spec.failure);
  const SubsetOptions o = subset_options(spec);
  const SubsetResult r = arena.execute([&] { return subset_simulation(engine, o); });
  out.estimated = true;
  out.probability = r.probability;
  out.cov = r.cov;
  out.plants = r.runs;
  out.levels = r.levels.empty() ? 0 : static_cast<std::uint32_t>(r.levels.size() - 1);
  out.converged = r.converged;
  if (r.probability == 0.0 && r.levels.size() > 1) {
    out.bound = 1.0;
    for (std::size_t j = 0; j + 1 < r.levels.size(); ++j) out.bound *= r.levels[j].conditional_probability;
  }
  return out;
}

/// One controller on the validation campaign.
TuneValidation validate(const Campaign& campaign, std::uint32_t controller, const TuneSpec& t, tbb::task_arena& arena,
                        bool show_progress) {
  TuneValidation v;
  const ControllerEntry& entry = campaign.study().controllers.at(controller);
  v.label = entry.label;
  arena.execute([&] { v.run_records = RunSet(campaign, controller).run(*entry.controller); });
  record_summary(summarize(t, v.run_records), v);
  const std::uint64_t samples = campaign.num_samples();
  v.plants = samples;
  std::vector<bool> bad(samples, false);
  for (std::size_t i = 0; i < v.run_records.size(); ++i) {
    if (v.run_records[i].status != RunStatus::kOk) bad[i % samples] = true;
  }
  v.plants_not_ok = static_cast<std::uint64_t>(std::count(bad.begin(), bad.end(), true));
  v.plants_not_ok_upper95 = clopper_pearson_upper(v.plants_not_ok, v.plants, 0.95);
  if (t.validation_reliability && campaign.study().reliability) {
    if (show_progress) fmt::print(stderr, "rths: validation: probability of failure of {} by subset simulation...\n", v.label);
    v.reliability = validation_failure_probability(campaign, controller, *campaign.study().reliability, arena);
    if (show_progress) {
      const ValidationReliability& r = v.reliability;
      fmt::print(stderr, "rths: validation: {}: {}, {} plants x {} runs\n", v.label,
                 r.probability > 0.0 ? fmt::format("P_f {:.3g} (CoV {:.2f})", r.probability, r.cov)
                                     : fmt::format("no failure found, P_f < {:.1e}", r.bound),
                 r.plants, campaign.study().cases.size() * campaign.study().motions.size());
    }
  }
  return v;
}

/// The original entry, the tuned one and the study's other controllers on fresh plants.
std::vector<TuneValidation> run_validation(const Study& study, const std::vector<double>& original,
                                           const std::vector<double>& tuned, tbb::task_arena& arena,
                                           bool show_progress) {
  const TuneSpec& t = *study.tune;
  Study v = study;
  v.seed = validation_seed(study);
  v.method = SamplingMethod::kMonteCarlo;  // independent plants: what the Clopper–Pearson bound assumes
  v.nominal_sample = false;
  v.perturbed_samples = t.validation_samples;
  v.saltelli_base = 0;
  v.histories = HistoryPolicy{};
  v.reliability = validation_reliability_spec(study);
  v.tune.reset();
  ControllerEntry tuned_entry = study.controllers.at(t.controller_index);
  tuned_entry.label = tuned_label(tuned_entry.label);
  tuned_entry.spec = tuned_spec(study, tuned);
  tuned_entry.controller = make_controller(tuned_entry.spec, ControllerContext{});
  v.controllers.push_back(std::move(tuned_entry));
  const Campaign campaign(std::move(v));
  const auto tuned_index = static_cast<std::uint32_t>(campaign.study().controllers.size() - 1);
  std::vector<TuneValidation> out;
  out.push_back(validate(campaign, static_cast<std::uint32_t>(t.controller_index), t, arena, show_progress));
  out.back().role = "original";
  out.back().parameters = original;
  out.push_back(validate(campaign, tuned_index, t, arena, show_progress));
  out.back().role = "tuned";
  out.back().parameters = tuned;
  for (std::uint32_t i = 0; i < tuned_index; ++i) {
    if (i == t.controller_index) continue;
    out.push_back(validate(campaign, i, t, arena, show_progress));
    out.back().role = "other";
  }
  return out;
}


}  // namespace

bool TuneOptions::IsValid(std::string* why) const {
  if (threads < 0 || threads > 4096) {
    if (why) *why = fmt::format("threads = {}, expected 0 (all the CPUs this process may use) .. 4096", threads);
    return false;
  }
  if (!(log_interval_s > 0)) {
    if (why) *why = fmt::format("log_interval_s = {}, expected > 0", log_interval_s);
    return false;
  }
  return true;
}

std::filesystem::path default_tune_output(const Study& study) {
  std::filesystem::path p = study.output;
  if (p.extension() == ".h5") p.replace_extension();
  p += ".tune.h5";
  return p;
}

std::uint64_t validation_seed(const Study& study) {
  return stable_hash("rths tune validation:" + std::to_string(study.seed));
}

std::string tuned_label(const std::string& label) { return label + "-tuned"; }

ReliabilitySpec validation_reliability_spec(const Study& study) {
  if (study.reliability) return *study.reliability;
  ReliabilitySpec spec;
  spec.failure = {FailureEvent{}};  // "not-ok"
  spec.seed = validation_seed(study);
  spec.where = "rths tune validation";
  return spec;
}

ControllerSpec tuned_spec(const Study& study, const std::vector<double>& values) {
  const TuneSpec& t = *study.tune;
  ControllerSpec spec = study.controllers.at(t.controller_index).spec;
  for (std::size_t i = 0; i < t.parameters.size(); ++i) spec.parameters.set(t.parameters[i].name, values.at(i), "rths tune");
  return spec;
}

TuneEvaluation evaluate_parameters(const Campaign& campaign, const std::vector<double>& values) {
  const Study& study = campaign.study();
  if (!study.tune) throw std::logic_error("evaluate_parameters: the study has no [tune]");
  const TuneSpec& t = *study.tune;
  TuneEvaluation e;
  e.parameters = values;
  const auto controller = make_controller(tuned_spec(study, values), ControllerContext{});
  const std::vector<RunRecord> records = RunSet(campaign, static_cast<std::uint32_t>(t.controller_index)).run(*controller);
  record_summary(summarize(t, records), e);
  return e;
}

namespace {

/// A tuning file's identity before its evaluations: the study, the [tune] settings, the
/// validation's settings, the searched parameters and their start values, this rths.
TuneFile tune_file_identity(const Study& study) {
  const TuneSpec& t = *study.tune;
  TuneFile f;
  f.study_name = study.name;
  f.study_hash = study.hash();
  f.study_text = study.text;
  f.controller = t.controller;
  f.objective = t.objective.text();
  f.budget = t.budget;
  f.seed = t.seed;
  f.algorithm = t.algorithm();
  f.global_share = t.global_share;
  f.samples = study.num_samples();
  for (const auto& c : study.cases) f.cases.push_back(c.label);
  for (const auto& m : study.motions) f.motions.push_back(m.label);
  for (const auto& c : t.constraints) f.constraints.push_back(c.text());
  f.validation_samples = t.validation_samples;
  f.validation_seed = validation_seed(study);
  const ReliabilitySpec reliability = validation_reliability_spec(study);
  if (t.validation_reliability) {
    for (const auto& e : reliability.failure) f.validation_failure.push_back(e.text());
    f.validation_samples_per_level = reliability.samples_per_level;
    f.validation_conditional_probability = reliability.conditional_probability;
    f.validation_max_levels = reliability.max_levels;
    f.validation_reliability_seed = reliability.seed;
  }
  f.rths_version = kVersion;
  f.git_commit = kGitCommit;
  f.created_utc = utc_now();
  for (const auto& p : t.parameters) {
    f.parameter_names.push_back(p.name);
    f.lower.push_back(p.lower);
    f.upper.push_back(p.upper);
    f.log_scale.push_back(p.log);
  }
  f.original = original_values(study);
  return f;
}

}  // namespace

TuneFile run_tune(const Study& study, const TuneOptions& options) {
  if (!study.tune) throw InputError("study '" + study.name + "' has no [tune] table (see docs/study-format.md)");
  std::string why;
  if (!options.IsValid(&why)) throw InputError("tune options: " + why);
  const TuneSpec& t = *study.tune;
  const std::filesystem::path output = options.output.empty() ? default_tune_output(study) : options.output;
  const std::filesystem::path journal_file = journal_path(output);
  std::error_code ec;
  if (!output.parent_path().empty()) std::filesystem::create_directories(output.parent_path());
  // One process at a time per tuning file: the journal's lock, taken before anything is read.
  const bool journal_existed = std::filesystem::exists(journal_file, ec);
  std::vector<TuneEvaluation> journaled;
  TuneJournal journal(journal_file, study.hash(), t.parameters.size(), t.constraints.size(), t.budget, journaled,
                      options.overwrite);
  if (std::filesystem::exists(output, ec) && !options.overwrite) {
    if (!journal_existed) journal.remove();  // refused or done: the journal made here goes
    if (!TuneFile::is_tune_file(output)) {
      throw InputError("'" + output.string() + "' exists and is not a tuning file; choose another --output or use --overwrite");
    }
    TuneFile done = TuneFile::read(output);
    if (done.study_hash != study.hash()) {
      throw InputError("'" + output.string() + "' holds the tuning of another study (or another version of this "
                       "study file); use --overwrite to replace it");
    }
    fmt::print(stderr, "rths: {} already holds this study's finished tuning (use --overwrite to run it again)\n",
               output.string());
    return done;
  }
  const auto start = Clock::now();
  const int threads = threads_or_available(options.threads);
  tbb::task_arena arena(std::max(1, threads));
  const Campaign campaign(study);
  if (!journaled.empty()) {
    fmt::print(stderr, "rths: resuming: {} evaluations from {}\n", journaled.size(), journal_file.string());
  }

  TuneFile f = tune_file_identity(study);

  const std::uint64_t already = std::min<std::uint64_t>(journaled.size(), t.budget);
  ProgressDisplay progress(options.progress, options.log_interval_s, t.budget, already, "evaluations");
  Search search(study, campaign, arena, journal, std::move(journaled), progress);
  f.evaluations = search.run(f.original);
  f.best = best_evaluation_index(f.evaluations);
  const TuneEvaluation& best = f.best_evaluation();
  progress.finish(f.evaluations.size() - search.resumed(),
                  best.feasible ? fmt::format("best {:.6g}", best.objective) : std::string("no feasible set"));

  if (options.progress != ProgressMode::kNone) {
    fmt::print(stderr, "rths: validating on {} fresh plants ({} controllers x {} runs)...\n", t.validation_samples,
               study.controllers.size() + 1, t.validation_samples * study.cases.size() * study.motions.size());
  }
  f.validation = run_validation(study, f.original, best.parameters, arena, options.progress != ProgressMode::kNone);
  f.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  f.write(output);
  journal.remove();
  return f;
}

}  // namespace rths
