#include "rths/reliability/reliability_study.hpp"

#include "rths/stability/linearised_loop.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/core.h>
#include <map>
#include <memory>
#include <system_error>

#include "io/journal_file.hpp"
#include "rths/error.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/reliability/design_point.hpp"
#include "rths/reliability/engine_limit_state.hpp"
#include "rths/reliability/monte_carlo.hpp"
#include "rths/reliability/standard_normal.hpp"
#include "rths/reliability/subset_simulation.hpp"
#include "rths/reliability/worst_case.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/stats/counter_random.hpp"
#include "rths/version.hpp"
#include "util/interruption.hpp"
#include "util/test_hooks.hpp"
#include "util/utc_time.hpp"
#include "util/available_cpus.hpp"

namespace rths {
namespace {

using journal::get;
using journal::put;

constexpr std::string_view kReliabilityJournalKind = "REL";  // magic "RTHSREL" + the layout version
/// Version 3: the limit states grade the approach to instability (failure_event.hpp) and every
/// estimator's purpose draws from its own stream: the values of a version 1 or 2 journal belong
/// to other points and other limit states, and are refused. Version 1 had no numerics version
/// in the header.
constexpr int kReliabilityJournalLayout = 3;
constexpr std::size_t kReliabilityIdentityBytes = 8 + 16 + 16;  // magic, study hash, the method and seed's hash
constexpr std::size_t kReliabilityNumericsBytes = 4;            // version 2: the numerics version u32

/// The journal of limit-state values: header (identity, numerics version), then records (estimate u32, count u32, g f64 ×
/// count, CRC-32 u32), each flushed to disk before the estimator uses its values.
class ValueJournal {
 public:
  ValueJournal(const std::filesystem::path& path, const std::string& identity, bool overwrite)
      : file_(std::make_unique<journal::JournalFile>(path, journal::LockedOutput{"reliability file", "--output"})) {
    std::string head = journal::magic(kReliabilityJournalKind, kReliabilityJournalLayout) + identity;
    head.resize(kReliabilityIdentityBytes, '0');
    const std::string identity_part = head;
    put(head, static_cast<std::uint32_t>(kNumericsVersion));
    std::uint64_t good = 0;
    const std::string& data = file_->contents();
    const std::optional<int> version = journal::layout_version(data, kReliabilityJournalKind);
    if (!overwrite && (version == 1 || version == 2)) {
      throw InputError("reliability journal '" + path.string() + "' was written by an older rths whose limit states "
                       "and random streams differ (journal version " + std::to_string(*version) + "); its values cannot "
                       "be resumed: use --overwrite to estimate again");
    }
    const std::size_t header_bytes = kReliabilityIdentityBytes + kReliabilityNumericsBytes;
    if (!overwrite && data.size() >= header_bytes) {
      if (data.compare(0, kReliabilityIdentityBytes, identity_part) != 0) {
        throw InputError("reliability journal '" + path.string() + "' belongs to another study, method or seed; "
                         "use --overwrite to discard it");
      }
      const char* numerics_at = data.data() + kReliabilityIdentityBytes;
      require_numerics_version(get<std::uint32_t>(numerics_at), "", "reliability journal '" + path.string() + "'",
                               "its values cannot be resumed with new ones; use --overwrite to estimate again");
      std::size_t pos = header_bytes;
      while (pos + 8 <= data.size()) {
        const char* p = data.data() + pos;
        const auto estimate = get<std::uint32_t>(p);
        const auto count = get<std::uint32_t>(p);
        const std::size_t bytes = 8 + 8 * static_cast<std::size_t>(count) + 4;
        if (!journal::sealed(data, pos, bytes)) break;
        auto& values = values_[estimate];
        for (std::uint32_t i = 0; i < count; ++i) values.push_back(get<double>(p));
        pos += bytes;
      }
      good = pos;
    }
    file_->start(good, head);
  }

  std::uint64_t size() const {
    std::uint64_t n = 0;
    for (const auto& [estimate, values] : values_) n += values.size();
    return n;
  }
  /// The journalled values of an estimate, in evaluation order.
  const std::vector<double>& values(std::uint32_t estimate) { return values_[estimate]; }

  void append(std::uint32_t estimate, std::span<const double> g) {
    std::string out;
    put(out, estimate);
    put(out, static_cast<std::uint32_t>(g.size()));
    for (double v : g) put(out, v);
    journal::seal(out);
    file_->append(std::move(out), "reliability-commit");
  }
  /// Removes the journal from its folder, still locked (the reliability file holds its values).
  void remove() { file_->remove(); }

 private:
  std::map<std::uint32_t, std::vector<double>> values_;
  std::unique_ptr<journal::JournalFile> file_;
};

/// The engine's model with the journal in front: values already journalled are replayed, the
/// others simulated and journalled. Counts the runs and reports progress.
class JournalledModel final : public LimitStateModel {
 public:
  JournalledModel(EngineLimitState& engine, ValueJournal& journal, std::uint32_t estimate, tbb::task_arena& arena,
                  std::function<void(std::uint64_t runs, std::uint64_t replayed)> progress)
      : engine_(engine), journal_(journal), estimate_(estimate), arena_(arena), progress_(std::move(progress)),
        replay_(journal.values(estimate)) {}
  std::size_t dimension() const override { return engine_.dimension(); }
  void evaluate(std::span<const double> u, std::span<double> g) override {
    if (interruption::requested()) throw std::runtime_error("interrupted");
    if (next_ + g.size() <= replay_.size()) {
      std::copy_n(replay_.begin() + static_cast<long>(next_), g.size(), g.begin());
      replayed_ += g.size();
    } else {
      arena_.execute([&] { engine_.evaluate(u, g); });
      journal_.append(estimate_, g);
      replay_.clear();  // a partial replay cannot be: what follows is simulated anew
    }
    next_ += g.size();
    runs_ += g.size();
    if (progress_) progress_(runs_, replayed_);
  }
  std::uint64_t runs() const { return runs_; }

 private:
  EngineLimitState& engine_;
  ValueJournal& journal_;
  std::uint32_t estimate_;
  tbb::task_arena& arena_;
  std::function<void(std::uint64_t, std::uint64_t)> progress_;
  std::vector<double> replay_;
  std::size_t next_ = 0;
  std::uint64_t runs_ = 0, replayed_ = 0;
};

std::string journal_identity(const Study& study) {
  const ReliabilitySpec& r = *study.reliability;
  std::string text = std::string(ReliabilitySpec::method_name(r.method));
  for (const auto& e : r.failure) text += "|" + e.text();
  text += fmt::format("|{}|{}|{}|{}|{}|{}|{}", r.samples_per_level, r.conditional_probability, r.max_levels, r.samples,
                      r.budget, r.box_half_width, r.seed);
  return study.hash() + fmt::format("{:016x}", stable_hash(text));
}

/// β from a probability: −Φ⁻¹(P_f), NaN when P_f is 0 or 1.
double beta_of(double p) { return p > 0.0 && p < 1.0 ? -normal_quantile(p) : std::nan(""); }

void record_point(const EngineLimitState& engine, const Campaign& campaign, std::span<const double> u,
                  ReliabilityEstimate& e) {
  e.point_u.assign(u.begin(), u.end());
  const SimulationResult run = engine.run(u);
  const PlantParameters plant = engine.plant(u);
  e.point.clear();
  for (const auto& spec : campaign.study().parameters) {
    if (spec.distribution.varies()) e.point.push_back(find_plant_parameter(spec.name)->value_in(plant));
  }
  e.point_status = std::string(to_string(run.status));
  e.point_criteria = run.criteria;
}

void estimate_subset(const ReliabilitySpec& spec, LimitStateModel& model, ReliabilityEstimate& e) {
  SubsetOptions o = subset_options(spec);
  SubsetResult r;
  for (std::uint32_t k = 0; k < spec.replicates; ++k) {
    o.seed = k == 0 ? spec.seed : stream_key(spec.seed, fmt::format("replicate:{}", k));
    SubsetResult each = subset_simulation(model, o);
    e.replicate_probability.push_back(each.probability);
    e.replicate_cov.push_back(each.cov);
    e.runs += each.runs;
    if (k == 0) r = std::move(each);
  }
  e.levels = static_cast<std::uint32_t>(r.levels.size());
  e.converged = r.converged;
  e.message = spec.replicates > 1 ? fmt::format("{} (the first of {} replicates)", r.message, spec.replicates) : r.message;
  combine_replicates(e);
  if (spec.replicates == 1) e.cov = r.cov;  // as the estimator reports it (NaN without failures)
  for (const auto& level : r.levels) {
    e.level_threshold.push_back(level.threshold);
    e.level_probability.push_back(level.conditional_probability);
    e.level_acceptance.push_back(level.acceptance_rate);
    e.level_gamma.push_back(level.gamma);
    e.level_u.push_back(level.u);
    e.level_g.push_back(level.g);
  }
}

void estimate_monte_carlo(const ReliabilitySpec& spec, LimitStateModel& model, ReliabilityEstimate& e) {
  MonteCarloOptions o;
  o.samples = spec.samples;
  o.seed = spec.seed;
  const MonteCarloResult r = monte_carlo(model, o);
  e.probability = r.probability;
  e.cov = r.cov;
  e.ci95_low = r.ci95_low;
  e.ci95_high = r.ci95_high;
  e.runs = r.runs;
  e.beta = beta_of(r.probability);
  e.message = r.failures ? fmt::format("{} failures in {} runs", r.failures, r.runs)
                         : fmt::format("no failure in {} runs: P_f < {:.3g} (one-sided 95 %)", r.runs, r.upper95);
}

void estimate_design_point(const ReliabilitySpec& spec, LimitStateModel& model, ReliabilityEstimate& e,
                           std::vector<double>& point) {
  DesignPointOptions o;
  if (spec.budget) o.budget = spec.budget;
  const DesignPointResult r = design_point(model, o);
  e.probability = r.probability;
  e.beta = r.beta;
  e.runs = r.runs;
  e.converged = r.converged;
  e.message = r.message;
  e.point_g = r.g;
  point = r.u;
}

void estimate_worst_case(const ReliabilitySpec& spec, LimitStateModel& model, ReliabilityEstimate& e,
                         std::vector<double>& point) {
  WorstCaseOptions o;
  o.half_width = spec.box_half_width;
  if (spec.budget) o.budget = spec.budget;
  const WorstCaseResult r = worst_case(model, o);
  e.runs = r.runs;
  e.point_g = r.g;
  e.message = fmt::format("worst of the box {}: g = {:.4g}{}", spec.box_text, r.g,
                          r.g <= 0.0 ? " (a failing plant)" : " (no failing plant found)");
  point = r.u;
}

/// One estimate by the [reliability] table's method; the design or worst point recorded with
/// its run.
ReliabilityEstimate estimate(const Campaign& campaign, EngineLimitState& engine, JournalledModel& model) {
  const ReliabilitySpec& spec = *campaign.study().reliability;
  ReliabilityEstimate e;
  e.method = std::string(ReliabilitySpec::method_name(spec.method));
  e.probability = e.cov = e.ci95_low = e.ci95_high = e.beta = std::nan("");
  std::vector<double> point;
  switch (spec.method) {
    case ReliabilitySpec::Method::kSubset: estimate_subset(spec, model, e); break;
    case ReliabilitySpec::Method::kMonteCarlo: estimate_monte_carlo(spec, model, e); break;
    case ReliabilitySpec::Method::kForm: estimate_design_point(spec, model, e, point); break;
    case ReliabilitySpec::Method::kWorstCase: estimate_worst_case(spec, model, e, point); break;
  }
  if (!point.empty()) record_point(engine, campaign, point, e);
  return e;
}

/// The file's identity: the study, the method and events, the space's axes.
ReliabilityFile file_identity(const Study& study) {
  ReliabilityFile f;
  f.study_name = study.name;
  f.study_hash = study.hash();
  f.study_text = study.text;
  f.method = std::string(ReliabilitySpec::method_name(study.reliability->method));
  for (const auto& e : study.reliability->failure) f.failure.push_back(e.text());
  f.seed = study.reliability->seed;
  for (const auto& p : study.parameters) {
    if (!p.distribution.varies()) continue;
    f.parameter_names.push_back(p.name);
    f.parameter_units.push_back(p.unit);
    f.parameter_distributions.push_back(p.distribution.describe());
  }
  return f;
}

}  // namespace

/// The replicates' agreement: the mean and its CoV (Au & Beck's variances of the K estimates,
/// summed), their sample CoV, and a warning when they disagree beyond their CoVs (their spread
/// more than twice the mean of their own) or one found no failure where another found some.
void combine_replicates(ReliabilityEstimate& e) {
  const auto k = static_cast<double>(e.replicate_probability.size());
  double sum = 0.0, var = 0.0, cov_sum = 0.0;
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < e.replicate_probability.size(); ++i) {
    const double p = e.replicate_probability[i], c = e.replicate_cov[i];
    sum += p;
    if (p > 0.0) {
      var += (c * p) * (c * p);
      cov_sum += c;
    } else {
      ++zeros;
    }
  }
  const double mean = sum / k;
  e.probability = mean;
  e.cov = mean > 0.0 ? std::sqrt(var) / k / mean : std::nan("");
  e.beta = beta_of(mean);
  if (k < 2) return;
  double ss = 0.0;
  for (double p : e.replicate_probability) ss += (p - mean) * (p - mean);
  e.replicate_spread = mean > 0.0 ? std::sqrt(ss / (k - 1.0)) / mean : std::nan("");
  // A replicate that found no failure reports no variance, so the CoV from the reported ones
  // understates the mean's; the replicates' own spread counts every one of them: the mean's CoV is
  // the larger of the two.
  if (std::isfinite(e.replicate_spread)) e.cov = std::max(e.cov, e.replicate_spread / std::sqrt(k));
  const double reported = zeros < e.replicate_probability.size()
                              ? cov_sum / static_cast<double>(e.replicate_probability.size() - zeros)
                              : std::nan("");
  if (zeros > 0 && zeros < e.replicate_probability.size()) {
    e.warning = fmt::format("{} of {} replicates found no failure where the others found P_f up to {:.2e}: a failure "
                            "region the chains can miss; check by Monte Carlo",
                            zeros, e.replicate_probability.size(),
                            *std::max_element(e.replicate_probability.begin(), e.replicate_probability.end()));
  } else if (std::isfinite(e.replicate_spread) && e.replicate_spread > 2.0 * reported) {
    e.warning = fmt::format("the replicates disagree beyond their CoVs (spread {:.2f} against {:.2f} reported)",
                            e.replicate_spread, reported);
  }
}

bool ReliabilityOptions::IsValid(std::string* why) const {
  if (threads < 0) {
    if (why) *why = fmt::format("threads = {}: expected 0 (all cores) or more", threads);
    return false;
  }
  return true;
}

std::filesystem::path default_reliability_output(const Study& study) {
  std::filesystem::path p = study.output;
  if (p.extension() == ".h5") p.replace_extension();
  p += ".reliability.h5";
  return p;
}

SubsetOptions subset_options(const ReliabilitySpec& spec) {
  SubsetOptions o;
  o.samples_per_level = spec.samples_per_level;
  o.conditional_probability = spec.conditional_probability;
  o.max_levels = spec.max_levels;
  o.seed = spec.seed;
  std::string why;
  if (!o.IsValid(&why)) throw InputError(spec.where + ": [reliability] " + why);
  return o;
}

namespace {

/// One rule for an analysis that fails (docs/model.md §13): a failure event that reads the
/// linearised margins of a controller the analysis refuses (at the nominal plant of every case)
/// would count every run as failed; such a study is refused before any run, naming the
/// controller, the case and the analysis's reason.
void refuse_unanalysable(const Study& study) {
  if (!needs_stability_margins(study.reliability->failure)) return;
  for (const auto& entry : study.controllers) {
    for (const auto& c : study.cases) {
      PlantParameters plant;
      if (entry.plant_gain) plant.command_gain = *entry.plant_gain;
      LinearisationOptions o;
      o.fidelity = entry.fidelity.value_or(study.fidelity);
      try {
        (void)linearise_loop(StructureCase::from_name_or_file(c.source), kDt_s, plant, *entry.controller, o);
      } catch (const std::exception& e) {
        throw InputError(fmt::format("study '{}': [reliability] failure needs the stability margins, which the analysis "
                                     "refuses for controller '{}' (case {}): {}; use \"not-ok\" or a criterion instead",
                                     study.name, entry.label, c.label, e.what()));
      }
    }
  }
}

}  // namespace

ReliabilityFile run_reliability(const Study& study, const ReliabilityOptions& options) {
  if (!study.reliability) {
    throw InputError("study '" + study.name + "' has no [reliability] table (see docs/study-format.md, \"Reliability\")");
  }
  std::string why;
  if (!options.IsValid(&why)) throw InputError("reliability options: " + why);
  refuse_unanalysable(study);
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path output = options.output.empty() ? default_reliability_output(study) : options.output;
  std::error_code ec;
  if (!output.parent_path().empty()) std::filesystem::create_directories(output.parent_path());
  // One process at a time per reliability file: the journal's lock, taken before anything is read.
  const std::filesystem::path journal_file = output.string() + ".journal";
  const bool journal_existed = std::filesystem::exists(journal_file, ec);
  ValueJournal journal(journal_file, journal_identity(study), options.overwrite);
  if (std::filesystem::exists(output, ec) && !options.overwrite && !ReliabilityFile::is_reliability_file(output)) {
    if (!journal_existed) journal.remove();
    throw InputError("'" + output.string() + "' exists and is not a reliability file; choose another --output or use --overwrite");
  }
  const Campaign campaign(study);
  if (journal.size() > 0 && options.resuming) options.resuming(journal.size());
  tbb::task_arena arena(threads_or_available(options.threads));
  ReliabilityFile f = file_identity(study);
  const std::size_t combinations = study.controllers.size() * study.cases.size() * study.motions.size();
  std::uint32_t index = 0;
  for (std::uint32_t ci = 0; ci < study.controllers.size(); ++ci) {
    for (std::uint32_t k = 0; k < study.cases.size(); ++k) {
      for (std::uint32_t m = 0; m < study.motions.size(); ++m, ++index) {
        EngineLimitState engine(campaign, ci, k, m, study.reliability->failure, reliability_noise(study, k, m));
        ReliabilityProgress progress;
        progress.combination = index;
        progress.combinations = combinations;
        progress.label = fmt::format("{}, case {}, {}", study.controllers[ci].label, study.cases[k].label,
                                     study.motions[m].label);
        JournalledModel model(engine, journal, index, arena, [&](std::uint64_t runs, std::uint64_t replayed) {
          progress.runs = runs;
          progress.replayed = replayed;
          progress.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (options.progress) options.progress(progress);
        });
        ReliabilityEstimate e = arena.execute([&] { return estimate(campaign, engine, model); });
        e.controller = study.controllers[ci].label;
        e.case_label = study.cases[k].label;
        e.motion = study.motions[m].label;
        f.estimates.push_back(std::move(e));
        campaign.release_scenario(k, m);
      }
    }
  }
  f.rths_version = kVersion;
  f.git_commit = kGitCommit;
  f.created_utc = utc_now();
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  f.write(output);
  journal.remove();
  return f;
}

}  // namespace rths
