#include "rths/tune/tune_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "rths/study/objective.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {
namespace {

/// Four significant digits in text (full precision in CSV and JSON, as every number cell).
Cell number(double x) {
  const int magnitude = std::isfinite(x) && x != 0.0 ? static_cast<int>(std::floor(std::log10(std::fabs(x)))) : 0;
  return Cell::number(x, std::clamp(3 - magnitude, 0, 12));
}

std::string parameters_text(const TuneFile& f, const std::vector<double>& values, bool full) {
  std::string s;
  for (std::size_t i = 0; i < f.parameter_names.size() && i < values.size(); ++i) {
    s += (s.empty() ? "" : ", ") + f.parameter_names[i] + " = " +
         (full ? fmt::format("{}", values[i]) : number(values[i]).display(TableFormat::kText));
  }
  return s.empty() ? "-" : s;
}

/// "failure = any of not-ok; subset simulation, 1000 plants per level, p0 = 0.1, seed 11".
std::string validation_failure_text(const TuneFile& f) {
  std::string events;
  for (const auto& e : f.validation_failure) events += (events.empty() ? "" : ", ") + e;
  return fmt::format("P_f: probability that a plant drawn from the study's distributions fails (any of {}) in any "
                     "case and motion, by subset simulation ({} plants per level, p0 = {}, at most {} levels, seed {})",
                     events, f.validation_samples_per_level, f.validation_conditional_probability,
                     f.validation_max_levels, f.validation_reliability_seed);
}

}  // namespace

namespace {

/// What was searched, how, and the best set (with its constraint values, one row each).
Table search_table(const TuneFile& f, bool full) {
  const TuneEvaluation& best = f.best_evaluation();
  std::uint64_t global = 0;
  for (const auto& e : f.evaluations) global += e.stage == 0 ? 1 : 0;
  Table search;
  search.title = fmt::format("Tuning of {} for {} (study {}): {} evaluations of {} runs each ({} plants x {} cases x {} "
                             "motions), algorithm {}, seed {}{}",
                             f.controller, f.objective, f.study_name, f.evaluations.size(),
                             f.evaluations.empty() ? 0 : f.evaluations.front().runs, f.samples, f.cases.size(),
                             f.motions.size(), f.algorithm, f.seed,
                             f.constraints.empty() ? "; a set is infeasible when a run is not ok"
                                                   : "; a set is infeasible when a run is not ok or it misses a "
                                                     "constraint (the best set's value of each below)");
  search.label = "tab:tune-search";
  search.headers = {"", "value"};
  search.rows = {
      {"evaluations (global + local)", fmt::format("{} ({} + {}) of budget {}", f.evaluations.size(), global,
                                                   f.evaluations.size() - global, f.budget)},
      {"infeasible sets", std::to_string(f.infeasible_count())},
      {"original", parameters_text(f, f.original, full)},
      {"best", fmt::format("evaluation {}: {}", best.index, parameters_text(f, best.parameters, full))},
      {"best " + f.objective, (full ? fmt::format("{}", best.objective) : number(best.objective).display(TableFormat::kText)) +
                                  (best.feasible ? "" : " (infeasible: no feasible set found)")},
  };
  for (std::size_t i = 0; i < f.constraints.size(); ++i) {
    const double value = i < best.constraint_values.size() ? best.constraint_values[i] : CriteriaStatistics::kNaN;
    search.rows.push_back({f.constraints[i], full ? fmt::format("{}", value) : number(value).display(TableFormat::kText)});
  }
  search.rows.push_back({"time", fmt::format("{:.1f} s", f.seconds)});
  return search;
}

/// The validation entries on the fresh plants: objective, feasibility, plants not ok and the bound.
Table validation_table(const TuneFile& f, bool full) {
  Table v;
  v.title = fmt::format("Validation on {} fresh plants (Monte Carlo, seed {}; no part in the search): {} over the runs "
                        "that finished ok; feasible: every run ok{}; plants on which any run was not ok, with the exact "
                        "one-sided 95 % (Clopper-Pearson) upper bound of their share",
                        f.validation_samples, f.validation_seed, f.objective,
                        f.constraints.empty() ? "" : " and every constraint met on these runs");
  v.label = "tab:tune-validation";
  v.headers = {"controller", "role", "parameters", f.objective, "feasible", "runs not ok", "plants not ok",
               "share not ok, 95 % upper bound"};
  v.latex_headers = {"controller", "role", "parameters", latex_escape(f.objective), "feasible",
                     "\\shortstack{runs\\\\not ok}", "\\shortstack{plants\\\\not ok}", "\\shortstack{95 \\% upper\\\\bound}"};
  for (const auto& e : f.validation) {
    v.rows.push_back({e.label, e.role, e.role == "other" ? "-" : parameters_text(f, e.parameters, full),
                      number(e.objective), e.feasible ? "yes" : "no", Cell::integer(static_cast<std::int64_t>(e.runs_not_ok)),
                      fmt::format("{}/{}", e.plants_not_ok, e.plants), Cell::number(e.plants_not_ok_upper95, 4)});
  }
  return v;
}

/// The validation entries' constraint values and probability of failure by subset simulation.
Table margins_table(const TuneFile& f, bool full) {
  const bool subset = !f.validation_failure.empty();
  Table t;
  t.title = fmt::format("Validation on {} fresh plants{}{}", f.validation_samples,
                        f.constraints.empty() ? "" : ": the constraints' statistics over the validation runs",
                        subset ? (f.constraints.empty() ? ": " : "; ") + validation_failure_text(f) +
                                     ", with its CoV and the plants it simulated (each in every case and motion)"
                               : "");
  t.label = "tab:tune-validation-failure";
  t.headers = {"controller"};
  t.latex_headers = {"controller"};
  for (const auto& c : f.constraints) {
    t.headers.push_back(c.substr(0, c.find_first_of("<>") - 1));
    t.latex_headers.push_back(latex_escape(t.headers.back()));
  }
  if (subset) {
    for (const char* h : {"P_f (subset)", "CoV", "plants simulated"}) t.headers.push_back(h);
    for (const char* h : {"$P_f$", "CoV", "\\shortstack{plants\\\\simulated}"}) t.latex_headers.push_back(h);
  }
  for (const auto& e : f.validation) {
    std::vector<Cell> row = {e.label};
    for (std::size_t i = 0; i < f.constraints.size(); ++i) {
      row.push_back(number(i < e.constraint_values.size() ? e.constraint_values[i] : CriteriaStatistics::kNaN));
    }
    if (subset) {
      const auto& r = e.reliability;
      Cell p = r.estimated ? Cell::probability(r.probability) : Cell::number(CriteriaStatistics::kNaN);
      if (r.estimated && r.probability == 0.0 && std::isfinite(r.bound) && !full) p = Cell(fmt::format("< {:.1e}", r.bound));
      row.push_back(p);
      row.push_back(Cell::number(r.estimated ? r.cov : CriteriaStatistics::kNaN, 2));
      row.push_back(Cell::integer(static_cast<std::int64_t>(r.plants)));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<Table> tune_tables(const TuneFile& f, TableFormat format) {
  const bool full = format == TableFormat::kCsv || format == TableFormat::kJson;
  std::vector<Table> out;
  out.push_back(search_table(f, full));
  if (!f.validation.empty()) {
    out.push_back(validation_table(f, full));
    if (!f.constraints.empty() || !f.validation_failure.empty()) out.push_back(margins_table(f, full));

    // Paired: the tuned entry against each other one, run by run (same plant, case, motion, noise).
    const TuneValidation* tuned = nullptr;
    for (const auto& e : f.validation) {
      if (e.role == "tuned") tuned = &e;
    }
    const Objective objective = Objective::parse(f.objective);
    if (tuned) {
      Table p;
      p.title = fmt::format("Paired comparison on the validation runs: {} against each controller (same plant, case, "
                            "motion and noise; lower J is better; pairs with a run not ok are left out; mean difference with its paired-t 95 % interval)",
                            tuned->label);
      p.label = "tab:tune-paired";
      p.headers = {"against", "J", "pairs", "share tuned better", "median difference", "mean difference", "CI95 low",
                   "CI95 high"};
      p.latex_headers = {"against", "J", "pairs", "share better", "median diff.", "mean diff.", "", ""};
      p.latex_intervals = {{6, "95 \\% CI"}};
      for (const auto& e : f.validation) {
        if (&e == tuned || e.run_records.size() != tuned->run_records.size()) continue;
        for (const int j : objective.criteria()) {
          std::vector<double> a, b;
          const auto ok_value = [j](const RunRecord& r) {
            return r.status == RunStatus::kOk ? r.criteria[j] : CriteriaStatistics::kNaN;
          };
          for (std::size_t i = 0; i < e.run_records.size(); ++i) {
            a.push_back(ok_value(tuned->run_records[i]));
            b.push_back(ok_value(e.run_records[i]));
          }
          const PairedComparison c = compare_paired(a, b);
          p.rows.push_back({e.label, fmt::format("J{}", j + 1), Cell::integer(static_cast<std::int64_t>(c.count)),
                            Cell::number(c.share_a_better, 3), number(c.median_difference.median),
                            number(c.mean_difference), number(c.ci95_low), number(c.ci95_high)});
        }
      }
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace rths
