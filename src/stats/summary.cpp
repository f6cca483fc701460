#include "rths/stats/stability_table.hpp"
#include "rths/stats/summary.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/stats/statistic.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {
namespace {

/// Criterion j of every sample, NaN where the rule leaves the run out (not ok, unless pooled).
std::vector<double> column(const ResultsFile::Combination& c, int j, std::size_t n, StatisticsRule rule) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool used = c.status[i] == static_cast<std::int8_t>(RunStatus::kOk) ||
                      (rule.include_not_ok && c.status[i] == static_cast<std::int8_t>(RunStatus::kForceLimit));
    out[i] = used ? c.criteria[i * kNumCriteria + static_cast<std::size_t>(j)] : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

/// "over the runs that finished ok (...)": the rule, for captions.
std::string rule_text(StatisticsRule rule) {
  return rule.include_not_ok ? "J over the runs that finished (ok and force limit pooled, --include-not-ok)"
                             : "J over the runs that finished ok; runs not ok are counted apart (rths summary's run "
                               "outcomes table)";
}

std::size_t index_of(const std::vector<std::string>& v, const std::string& label, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == label) return i;
  }
  std::string known;
  for (const auto& s : v) known += (known.empty() ? "" : ", ") + s;
  throw InputError(fmt::format("unknown {} '{}': the file has {}", what, label, known));
}

std::string j_latex(int j) { return criterion_latex(j); }
std::string j_text(int j) { return criterion_label(j); }

/// Runs of a combination that are done (not pending) and, of those, not ok.
std::pair<std::size_t, std::size_t> done_and_not_ok(const ResultsFile::Combination& c) {
  std::size_t done = 0, not_ok = 0;
  for (auto s : c.status) {
    done += s != kPendingStatus;
    not_ok += s > 0;
  }
  return {done, not_ok};
}

Cell wilcoxon_p(const SignedRankTest& w) {
  Cell c = Cell::p_value(w.p_value);
  if (w.exact) c.latex_note = "e";
  return c;
}

/// Half-width of a 95 % CI of the mean, for the decimals of a row.
double half_width(const SampleStatistics& s) { return 0.5 * (s.ci95_high - s.ci95_low); }

}  // namespace

std::string provenance(const ResultsFile& r) {
  std::string s = fmt::format("study {} (n = {}, {} sampling, seed {}", r.study_name, r.num_samples, r.method, r.seed);
  if (!r.complete) s += fmt::format("; partial: {} of {} runs", r.runs_done(), r.run_index().num_runs());
  return s + ")";
}

namespace {

/// What the study file asked its user to check (e.g. a blocks controller's unstable poles).
Table warnings_table(const ResultsFile& r) {
  Table w;
  w.title = "Warnings from the study file; " + provenance(r);
  w.headers = {"warning"};
  for (const auto& text : r.warnings) w.rows.push_back({text});
  w.partial = !r.complete;
  return w;
}

}  // namespace

/// Per controller, case and motion: runs done, their outcomes, the failure share (runs not ok)
/// with its exact interval, and the smallest margins.
Table outcomes_table(const ResultsFile& r) {
  Table t;
  t.title = "Run outcomes per controller, case and motion, " + provenance(r) +
            "; failure share: runs not ok (force limit, diverged, error) with its exact Clopper-Pearson 95 % interval; "
            "smallest graded margins (docs/model.md section 9)";
  t.label = "tab:" + r.study_name + "-outcomes";
  t.headers = {"controller", "case", "motion", "n", "ok", "force limit", "diverged", "error", "failure share",
               "CI95 low", "CI95 high", "min force_margin", "min command_margin"};
  t.latex_headers = {"controller", "case", "motion", "$n$", "ok", "$F_{\\max}$", "div.", "err.", "failed",
                     "", "", "min $g_f$", "min $g_c$"};
  t.latex_group_columns = 3;
  t.latex_intervals = {{9, "95 \\% CI"}};
  t.partial = !r.complete;
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    t.group_starts.push_back(t.rows.size());
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        const auto& comb = r.combinations[r.combination_index(ci, k, m)];
        std::array<std::uint64_t, 4> count{};
        std::vector<double> force, command;
        for (std::size_t i = 0; i < r.num_samples; ++i) {
          if (comb.status[i] == kPendingStatus) continue;
          ++count.at(static_cast<std::size_t>(comb.status[i]));
          force.push_back(comb.force_margin[i]);
          command.push_back(comb.command_margin[i]);
        }
        const std::uint64_t done = count[0] + count[1] + count[2] + count[3];
        const std::uint64_t failed = done - count[0];
        const auto ci95 = clopper_pearson_interval(failed, done);
        const double share = done ? static_cast<double>(failed) / static_cast<double>(done) : std::nan("");
        const StatisticKind min = StatisticKind::kMin;
        t.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], Cell::integer(static_cast<std::int64_t>(done)),
                          Cell::integer(static_cast<std::int64_t>(count[0])), Cell::integer(static_cast<std::int64_t>(count[1])),
                          Cell::integer(static_cast<std::int64_t>(count[2])), Cell::integer(static_cast<std::int64_t>(count[3])),
                          Cell::number(share, 3), Cell::number(ci95.low, 3), Cell::number(ci95.high, 3),
                          Cell::number(compute_statistic({min}, force), 4), Cell::number(compute_statistic({min}, command), 4)});
      }
    }
  }
  return t;
}

/// Per controller and case, the linearised loop's margins of each plant (the same for every
/// motion: the first motion whose run of the plant is done gives them); none for a file without
/// stability margins (format version < 4).
std::vector<Table> stability_tables(const ResultsFile& r) {
  std::vector<StabilityGroup> groups;
  bool any = false;
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      StabilityGroup g{r.controllers[ci], r.cases[k], {}, {}, {}, {}};
      for (std::size_t i = 0; i < r.num_samples; ++i) {
        bool margins = false;
        for (std::size_t m = 0; m < r.motions.size(); ++m) {
          const auto& comb = r.combinations[r.combination_index(ci, k, m)];
          if (comb.status[i] == kPendingStatus) continue;
          g.delay_tolerance_ms.push_back(comb.delay_tolerance_ms[i]);  // a run's own: every motion
          if (margins) continue;
          margins = true;  // the plant's: the first motion whose run is done
          g.stability_margin_per_s.push_back(comb.stability_margin_per_s[i]);
          g.delay_margin_ms.push_back(comb.delay_margin_ms[i]);
          g.margin_basis.push_back(static_cast<std::uint8_t>(comb.margin_basis[i]));
          any = any || !std::isnan(comb.stability_margin_per_s[i]);
        }
      }
      groups.push_back(std::move(g));
    }
  }
  if (!any) return {};
  return {stability_table(groups,
                          "Stability of the linearised loop per controller and case, " + provenance(r) +
                              ": plants whose analysis failed (counted apart, neither stable nor unstable), plants whose "
                              "loop is unstable (stability_margin <= 0) and that probability over the plants analysed "
                              "with its exact Clopper-Pearson 95 % interval; medians of stability_margin (1/s) and "
                              "delay_margin_ms (ms); the margins' basis (exact: a linear law; linearised, non-smooth: "
                              "at rest, where the simulation may differ; frozen: adaptation held); with "
                              "delay_tolerance_ms, its median and 5 % quantile over the runs, by simulation "
                              "(docs/model.md section 13)",
                          "tab:" + r.study_name + "-stability", !r.complete)};
}

namespace {

/// One row per controller, case, motion and criterion: n, not ok and summary_statistics().
Table statistics_table(const ResultsFile& r, StatisticsRule rule) {
  const std::size_t n = r.num_samples;
  Table t;
  t.title = "J statistics per controller, case and motion, " + provenance(r) + "; " + rule_text(rule) +
            "; n: runs used, not ok: runs left out or without J; CI95: Student-t interval of the mean; decimals "
            "follow its half-width";
  t.label = "tab:" + r.study_name + "-statistics";
  t.headers = {"controller", "case", "motion", "J", "n", "not ok"};
  for (const Statistic& stat : summary_statistics()) {
    if (stat.kind == StatisticKind::kCi95Low) t.latex_intervals = {{t.headers.size(), "95 \\% CI"}};
    t.headers.push_back(stat.header());
  }
  t.latex_group_columns = 3;
  t.partial = !r.complete;
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        const auto& comb = r.combinations[r.combination_index(ci, k, m)];
        const auto not_ok = done_and_not_ok(comb).second;
        t.group_starts.push_back(t.rows.size());
        for (int j = 0; j < kNumCriteria; ++j) {
          const SampleValues values(column(comb, j, n, rule));
          const double half = 0.5 * (values.statistic({StatisticKind::kCi95High}) - values.statistic({StatisticKind::kCi95Low}));
          const int d = decimals_for_uncertainty(half);
          std::vector<Cell> row = {r.controllers[ci], r.cases[k], r.motions[m],
                                   std::string(criteria_schema()[static_cast<std::size_t>(j)].name),
                                   Cell::integer(static_cast<std::int64_t>(values.count())),
                                   Cell::integer(static_cast<std::int64_t>(not_ok))};
          for (const Statistic& stat : summary_statistics()) row.push_back(Cell::number(values.statistic(stat), d));
          t.rows.push_back(std::move(row));
        }
      }
    }
  }
  return t;
}

/// A table of the benchmark papers' layout: criteria first..last (0-based, inclusive) as mean ±
/// std, or on the nominal plant.
struct PaperPart {
  std::string what;
  int first, last;
  bool nominal;
};

/// The papers' groups (CriterionInfo::paper_group: J1–J5, the specimen's floor, tracking and
/// accuracy; J6–J9, floors 2 and 3), then all criteria on the nominal plant.
std::vector<PaperPart> paper_parts() {
  const auto group_part = [](int group, const char* what) {
    int first = kNumCriteria, last = -1;
    for (int j = 0; j < kNumCriteria; ++j) {
      if (criteria_schema()[static_cast<std::size_t>(j)].paper_group != group) continue;
      first = std::min(first, j);
      last = std::max(last, j);
    }
    return PaperPart{fmt::format("{}-{} ({})", criteria_schema()[static_cast<std::size_t>(first)].name,
                                 criteria_schema()[static_cast<std::size_t>(last)].name, what),
                     first, last, false};
  };
  return {group_part(0, "floor 1: tracking and accuracy"), group_part(1, "floors 2 and 3"),
          {fmt::format("{}-{} on the nominal plant", criteria_schema().front().name, criteria_schema().back().name), 0,
           kNumCriteria - 1, true}};
}

/// One part for motion m: a row per case and controller.
Table paper_table(const ResultsFile& r, std::size_t m, const PaperPart& part, StatisticsRule rule) {
  const std::string from = provenance(r);
  Table p;
  p.title = part.nominal ? fmt::format("{}, {}; {}", part.what, r.motions[m], from)
                         : fmt::format("Mean ± standard deviation of {}, {}; {}; {}; decimals follow the 95 % CI of the mean",
                                       part.what, r.motions[m], from, rule_text(rule));
  p.label = fmt::format("tab:{}-{}-{}-{}", r.study_name, r.motions[m], part.nominal ? "nominal" : "mean", part.first + 1);
  p.headers = {"Case", "Controller"};
  p.latex_headers = {"Case", "Controller"};
  for (int j = part.first; j <= part.last; ++j) {
    p.headers.push_back(j_text(j));
    p.latex_headers.push_back(j_latex(j));
  }
  p.latex_group_columns = 1;
  p.partial = !r.complete;
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
      const auto& comb = r.combinations[r.combination_index(ci, k, m)];
      std::vector<Cell> row = {"Case " + r.cases[k], r.controllers[ci]};
      for (int j = part.first; j <= part.last; ++j) {
        if (part.nominal) {
          row.push_back(Cell::number(comb.criteria[static_cast<std::size_t>(j)], j == 0 ? 1 : 2));
        } else {
          const auto s = describe(column(comb, j, r.num_samples, rule));
          row.push_back(Cell::plus_minus(s.mean, s.std, decimals_for_uncertainty(half_width(s), 2)));
        }
      }
      p.rows.push_back(std::move(row));
    }
  }
  return p;
}

}  // namespace

std::vector<Table> summary_tables(const ResultsFile& r, TableFormat format, StatisticsRule rule) {
  std::vector<Table> out;
  if (!r.warnings.empty()) out.push_back(warnings_table(r));  // said first
  Table statistics = statistics_table(r, rule);
  if (format == TableFormat::kLatex) {  // the papers' layout per motion, then the full table
    const bool has_nominal = r.num_samples > 0 && r.nominal[0] == 1;
    for (std::size_t m = 0; m < r.motions.size(); ++m) {
      for (const PaperPart& part : paper_parts()) {
        if (!part.nominal || has_nominal) out.push_back(paper_table(r, m, part, rule));
      }
    }
  }
  out.push_back(std::move(statistics));
  out.push_back(outcomes_table(r));
  for (auto& t : stability_tables(r)) out.push_back(std::move(t));
  return out;
}

Threshold parse_threshold(const std::string& text) {
  const auto bad = [&](const char* why) {
    return InputError("--threshold '" + text + "': " + why + " (expected CRITERION=VALUE with a criterion " +
                      criterion_range_text() + ", e.g. J4=10, or a margin, e.g. force_margin=0.1)");
  };
  const auto eq = text.find('=');
  const auto quantity = eq == std::string::npos ? std::nullopt : parse_run_quantity(std::string_view(text).substr(0, eq));
  if (!quantity) throw bad("not a criterion and a value");
  Threshold t;
  t.quantity = *quantity;
  const char* first = text.data() + eq + 1;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, t.value);
  if (first == last || ec != std::errc{} || ptr != last || !std::isfinite(t.value)) throw bad("the value is not a finite number");
  return t;
}

int parse_criterion_option(const std::string& text, const std::string& option) {
  const auto criterion = rths::parse_criterion(text);
  if (!criterion) throw InputError(option + " '" + text + "': expected a criterion " + criterion_range_text());
  return *criterion;
}

std::vector<Table> exceedance_tables(const ResultsFile& r, const std::vector<Threshold>& thresholds) {
  std::vector<Table> out;
  for (const Threshold& th : thresholds) {
    const RunQuantity& q = th.quantity;
    r.require(q, "--threshold " + q.name());
    const bool criterion = q.higher_is_worse();
    const std::string beyond = criterion ? "above" : "below";
    Table t;
    t.title = criterion ? fmt::format("Exceedance of {} > {} {}: share of runs above the threshold with its exact "
                                      "Clopper-Pearson 95 % interval; runs that did not finish (diverged, error) count "
                                      "as above; {}",
                                      q.name(), th.value, q.unit(), provenance(r))
                        : fmt::format("Shortfall of {} < {} {}: share of runs below the threshold with its exact "
                                      "Clopper-Pearson 95 % interval; {}{}",
                                      q.name(), th.value, q.unit(),
                                      q.kind == RunQuantity::Kind::kStabilityMargin || q.kind == RunQuantity::Kind::kDelayMargin
                                          ? "the margin of the plant's linearised loop, NaN counted as below (docs/model.md "
                                            "section 13); "
                                      : q.kind == RunQuantity::Kind::kDelayTolerance
                                          ? "the added command delay each run tolerates by simulation, a run not ok "
                                            "without added delay at -1 tick (docs/model.md section 13); "
                                          : "runs that stopped early have margins below -1; ",
                                      provenance(r));
    t.label = fmt::format("tab:{}-exceedance-{}", r.study_name, q.name());
    t.headers = {"controller", "case", "motion", criterion ? "J" : "quantity", "threshold", "n", beyond,
                 "share " + beyond, "CI95 low", "CI95 high"};
    t.latex_group_columns = 1;
    t.latex_hidden_columns = {3, 4};
    t.latex_intervals = {{8, "95 \\% CI"}};
    t.partial = !r.complete;
    for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
      t.group_starts.push_back(t.rows.size());
      for (std::size_t k = 0; k < r.cases.size(); ++k) {
        for (std::size_t m = 0; m < r.motions.size(); ++m) {
          const std::size_t c = r.combination_index(ci, k, m);
          std::uint64_t done = 0, count = 0;
          for (std::size_t i = 0; i < r.num_samples; ++i) {
            if (!r.has_run(c, i)) continue;
            ++done;
            const RunRecord run = r.record(c, i);
            const double v = q.of(run);
            // NaN counts as beyond: a J of a run that did not finish, a margin never recorded.
            count += criterion ? !run.finished() || !(v <= th.value) : !(v >= th.value);
          }
          const auto ci95 = clopper_pearson_interval(count, done);
          const double share = done ? static_cast<double>(count) / static_cast<double>(done) : std::nan("");
          t.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], q.name(), Cell::number(th.value, 2),
                            Cell::integer(static_cast<std::int64_t>(done)), Cell::integer(static_cast<std::int64_t>(count)),
                            Cell::number(share, 3), Cell::number(ci95.low, 3), Cell::number(ci95.high, 3)});
        }
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Table> comparison_tables(const ResultsFile& r, const std::string& a, const std::string& b,
                                     StatisticsRule rule) {
  const std::size_t ia = index_of(r.controllers, a, "controller");
  const std::size_t ib = index_of(r.controllers, b, "controller");
  Table t;
  const auto title = [&](const char* mean_ci, const char* exact_mark) {
    return fmt::format("Paired comparison {} vs {} (lower J is better; pairs where both finished ok{}): share of samples "
                       "where {} is better, mean difference with its paired-t 95 % CI{}, median difference with its "
                       "order-statistic 95 % CI, two-sided Wilcoxon signed-rank p-value (exact without ties for at most "
                       "{} nonzero differences{}, otherwise normal approximation with tie and continuity corrections); {}",
                       a, b, rule.include_not_ok ? ", force limit pooled" : "", a, mean_ci, kWilcoxonExactMax, exact_mark,
                       provenance(r));
  };
  t.title = title("", "");
  t.latex_title = title(" (± half its width)", ", marked e");
  t.label = "tab:" + r.study_name + "-compare";
  t.headers = {"case", "motion", "J", "pairs", "share " + a + " better", "mean " + a + " - " + b, "CI95 low", "CI95 high",
               "median " + a + " - " + b, "median CI95 low", "median CI95 high", "Wilcoxon p", "Wilcoxon method"};
  t.latex_headers = {"case", "motion", "J", "pairs", "share", "mean diff.", "", "", "median diff.", "", "", "Wilcoxon $p$", ""};
  t.latex_group_columns = 2;
  t.latex_plus_minus = {5};
  t.latex_intervals = {{9, "95 \\% CI"}};
  t.latex_hidden_columns = {12};
  t.partial = !r.complete;
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    for (std::size_t m = 0; m < r.motions.size(); ++m) {
      t.group_starts.push_back(t.rows.size());
      const auto& ca = r.combinations[r.combination_index(ia, k, m)];
      const auto& cb = r.combinations[r.combination_index(ib, k, m)];
      for (int j = 0; j < kNumCriteria; ++j) {
        const auto c = compare_paired(column(ca, j, r.num_samples, rule), column(cb, j, r.num_samples, rule));
        const int d = decimals_for_uncertainty(0.5 * (c.ci95_high - c.ci95_low), 2);
        t.rows.push_back({r.cases[k], r.motions[m], fmt::format("J{}", j + 1), Cell::integer(static_cast<std::int64_t>(c.count)),
                          Cell::number(c.share_a_better, 3), Cell::number(c.mean_difference, d), Cell::number(c.ci95_low, d),
                          Cell::number(c.ci95_high, d), Cell::number(c.median_difference.median, d),
                          Cell::number(c.median_difference.low, d), Cell::number(c.median_difference.high, d),
                          wilcoxon_p(c.wilcoxon), c.wilcoxon.nonzero == 0 ? "-" : (c.wilcoxon.exact ? "exact" : "normal")});
      }
    }
  }
  return {t};
}

namespace {

/// Why partial means of a design are not estimates, or "" when they are (Monte Carlo).
std::string partial_means_invalid(const ResultsFile& r) {
  if (r.method == "latin-hypercube") {
    return "Latin hypercube sampling stratifies each parameter over all N samples: the first n of them are not a "
           "Latin hypercube of size n (their strata are those of N), so their mean is not an estimate with a "
           "known interval. Run the study again with a larger samples count, or use method = \"monte-carlo\" to "
           "watch convergence.";
  }
  if (r.method == "saltelli") {
    return "A Saltelli design's samples are blocks (A, B, AB_i) of the base size N: a prefix of them is not a "
           "sample of the plant distribution, so its mean is not an estimate. Judge N by the width of the Sobol "
           "intervals of rths sensitivity instead.";
  }
  return "";
}

/// The rows of one criterion's convergence for one combination, appended to `t`.
void convergence_rows(const ResultsFile& r, std::size_t ci, std::size_t k, std::size_t m, int j, Table& t) {
  const auto& comb = r.combinations[r.combination_index(ci, k, m)];
  std::vector<double> values;
  std::size_t taken = 0;  // random samples looked at (done, nominal left out)
  auto row = [&] {
    const auto s = describe(values);
    const double half = 0.5 * (s.ci95_high - s.ci95_low);
    const int d = decimals_for_uncertainty(half);
    t.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], fmt::format("J{}", j + 1),
                      Cell::integer(static_cast<std::int64_t>(taken)), Cell::integer(static_cast<std::int64_t>(s.count)),
                      Cell::number(s.mean, d), Cell::number(half, d), Cell::number(100.0 * half / std::fabs(s.mean), 1)});
  };
  std::size_t next = 8;
  for (std::size_t i = 0; i < r.num_samples; ++i) {
    if (r.nominal[i] == 1 || comb.status[i] == kPendingStatus) continue;
    ++taken;
    const bool ok = comb.status[i] == static_cast<std::int8_t>(RunStatus::kOk);  // the rule of the J statistics
    values.push_back(ok ? comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)] : std::nan(""));
    if (taken == next) {
      row();
      next *= 2;
    }
  }
  if (taken > 0 && taken != next / 2) row();  // all samples, unless that was the last power of 2
}

Table convergence_skeleton(const ResultsFile& r, const std::string& what) {
  Table t;
  t.title = fmt::format("Convergence of {}: running mean over the first n random samples (nominal sample left out, "
                        "runs not ok skipped) and the half-width of its Student-t 95 % CI; {}",
                        what, provenance(r));
  t.label = "tab:" + r.study_name + "-convergence";
  t.headers = {"controller", "case", "motion", "J", "n", "ok", "mean", "CI95 half-width", "half-width (% of mean)"};
  t.latex_group_columns = 3;
  t.partial = !r.complete;
  return t;
}

}  // namespace

std::vector<Table> convergence_tables(const ResultsFile& r, int criterion) {
  if (const std::string why = partial_means_invalid(r); !why.empty()) {
    Table t;
    t.title = fmt::format("Convergence of J{} is not shown for a {} design; {}", criterion + 1, r.method, provenance(r));
    t.headers = {"why"};
    t.rows.push_back({why});
    t.partial = !r.complete;
    return {t};
  }
  Table t = convergence_skeleton(r, fmt::format("J{}", criterion + 1));
  t.latex_hidden_columns = {3};
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        t.group_starts.push_back(t.rows.size());
        convergence_rows(r, ci, k, m, criterion, t);
      }
    }
  }
  return {t};
}

Table convergence_table_all(const ResultsFile& r) {
  Table t = convergence_skeleton(r, criteria_span_text());
  if (!partial_means_invalid(r).empty()) return t;
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        for (int j = 0; j < kNumCriteria; ++j) convergence_rows(r, ci, k, m, j, t);
      }
    }
  }
  return t;
}


}  // namespace rths
