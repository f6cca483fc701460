#include "rths/reliability/reliability_tables.hpp"

#include <cmath>
#include <fmt/core.h>

namespace rths {
namespace {

std::string provenance(const ReliabilityFile& f) {
  std::string events;
  for (const auto& e : f.failure) events += (events.empty() ? "" : ", ") + e;
  return fmt::format("study {}, failure = any of {}; over {} (seed {})", f.study_name, events,
                     [&] {
                       std::string axes;
                       for (std::size_t k = 0; k < f.parameter_names.size(); ++k) {
                         axes += (axes.empty() ? "" : ", ") + f.parameter_names[k] + " ~ " + f.parameter_distributions[k];
                       }
                       return axes;
                     }(),
                     f.seed);
}

}  // namespace

std::vector<Table> reliability_tables(const ReliabilityFile& f) {
  std::vector<Table> out;
  Table t;
  t.title = "Probability of failure per controller, case and motion by " + f.method + ", " + provenance(f) +
            "; CoV: subset simulation (Au & Beck) or Monte Carlo; CI95: exact Clopper-Pearson (Monte Carlo); beta: "
            "FORM's reliability index, otherwise -Phi^-1(P_f)";
  t.label = "tab:" + f.study_name + "-reliability";
  t.headers = {"controller", "case", "motion", "method", "failure probability", "CoV", "CI95 low", "CI95 high",
               "runs", "levels", "beta"};
  t.latex_headers = {"controller", "case", "motion", "method", "$P_f$", "CoV", "", "", "runs", "levels", "$\\beta$"};
  t.latex_group_columns = 3;
  t.latex_hidden_columns = {3};  // the method: in the caption
  t.latex_intervals = {{6, "95 \\% CI"}};
  const double nan = std::nan("");
  for (const auto& e : f.estimates) {
    const bool subset = e.method == "subset";
    Cell p = Cell::probability(e.probability);
    if (subset && e.probability == 0.0 && e.level_probability.size() > 1) {
      // No failure at the last level: P_f is below that level's event's probability.
      double bound = 1.0;
      for (std::size_t j = 0; j + 1 < e.level_probability.size(); ++j) bound *= e.level_probability[j];
      p = Cell(fmt::format("< {:.1e}", bound));
    }
    t.rows.push_back({e.controller, e.case_label, e.motion, e.method, p,
                      Cell::number(e.cov, 2), Cell::probability(e.ci95_low), Cell::probability(e.ci95_high),
                      Cell::integer(static_cast<std::int64_t>(e.runs)),
                      subset ? Cell::integer(e.levels) : Cell::number(nan), Cell::number(e.beta, 2)});
  }
  out.push_back(std::move(t));
  bool replicated = false;
  for (const auto& e : f.estimates) replicated = replicated || e.replicate_probability.size() > 1;
  if (replicated) {
    Table r;
    r.title = "Independent replicates of subset simulation, " + provenance(f) +
              ": each replicate's P_f; their spread (sample CoV) beside the mean of the CoVs they report (Au & Beck); "
              "the table above gives their mean";
    r.label = "tab:" + f.study_name + "-replicates";
    r.headers = {"controller", "case", "motion", "replicates", "P_f of each", "spread CoV", "reported CoV", "warning"};
    r.latex_group_columns = 3;
    for (const auto& e : f.estimates) {
      std::string each;
      double cov_sum = 0.0;
      std::size_t with = 0;
      for (std::size_t i = 0; i < e.replicate_probability.size(); ++i) {
        each += fmt::format("{}{:.2e}", i ? ", " : "", e.replicate_probability[i]);
        if (std::isfinite(e.replicate_cov[i])) {
          cov_sum += e.replicate_cov[i];
          ++with;
        }
      }
      r.rows.push_back({e.controller, e.case_label, e.motion,
                        Cell::integer(static_cast<std::int64_t>(e.replicate_probability.size())), each,
                        Cell::number(e.replicate_spread, 2), Cell::number(with ? cov_sum / static_cast<double>(with) : nan, 2),
                        e.warning.empty() ? "-" : e.warning});
    }
    out.push_back(std::move(r));
  }
  bool points = false;
  for (const auto& e : f.estimates) points = points || !e.point_u.empty();
  if (points) {
    Table p;
    p.title = std::string(f.method == "form" ? "Design points (the most probable failing plants)" : "Worst plants of the box") +
              ", in the parameters' units, with the run there; " + provenance(f);
    p.label = "tab:" + f.study_name + "-points";
    p.headers = {"controller", "case", "motion"};
    for (std::size_t k = 0; k < f.parameter_names.size(); ++k) p.headers.push_back(f.parameter_names[k] + " (" + f.parameter_units[k] + ")");
    for (const char* h : {"g", "status", "J2", "J4"}) p.headers.push_back(h);
    p.latex_headers = {"controller", "case", "motion"};
    for (std::size_t k = 0; k < f.parameter_names.size(); ++k) p.latex_headers.push_back(f.parameter_names[k]);
    for (const char* h : {"$g$", "status", "$J_2$", "$J_4$"}) p.latex_headers.push_back(h);
    p.latex_group_columns = 3;
    for (const auto& e : f.estimates) {
      if (e.point_u.empty()) continue;
      std::vector<Cell> row = {e.controller, e.case_label, e.motion};
      for (double x : e.point) row.push_back(Cell::number(x, 4));
      row.push_back(Cell::number(e.point_g, 3));
      row.push_back(e.point_status);
      row.push_back(Cell::number(e.point_criteria[1], 2));
      row.push_back(Cell::number(e.point_criteria[3], 2));
      p.rows.push_back(std::move(row));
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace rths
