#include "rths/study/summary.hpp"

#include <cmath>
#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/study/statistics.hpp"

namespace rths {
namespace {

std::string num(double v, int digits = 3) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "nan"; }

std::vector<double> column(const ResultsFile::Combination& c, int j, std::size_t n) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = c.criteria[i * kNumCriteria + static_cast<std::size_t>(j)];
  return out;
}

std::string status_name(std::int8_t s) {
  if (s == kPendingStatus) return "pending";
  return std::string(to_string(static_cast<RunStatus>(s)));
}

std::size_t index_of(const std::vector<std::string>& v, const std::string& label, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == label) return i;
  }
  std::string known;
  for (const auto& s : v) known += (known.empty() ? "" : ", ") + s;
  throw InputError(fmt::format("unknown {} '{}': the file has {}", what, label, known));
}

std::string j_header(int j, TableFormat f) {
  if (f == TableFormat::kLatex) return j == 0 ? "$J_1$ (ms)" : fmt::format("$J_{}$ (\\%)", j + 1);
  return j == 0 ? "J1 (ms)" : fmt::format("J{} (%)", j + 1);
}

}  // namespace

std::vector<Table> summary_tables(const ResultsFile& r, TableFormat format) {
  std::vector<Table> out;
  const std::size_t n = r.num_samples;
  Table t;
  t.title = fmt::format("Study {}: J statistics over {} samples ({} sampling, seed {}{})", r.study_name, n,
                        r.method, r.seed, r.complete ? "" : "; INCOMPLETE");
  t.label = "tab:" + r.study_name + "-statistics";
  t.headers = {"controller", "case", "motion", "J", "n", "not ok", "mean", "std", "min", "p5", "p50", "p95", "max",
               "CI95 low", "CI95 high"};
  t.numeric = {false, false, false, false, true, true, true, true, true, true, true, true, true, true, true};
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    for (std::size_t k = 0; k < r.cases.size(); ++k) {
      for (std::size_t m = 0; m < r.motions.size(); ++m) {
        const auto& comb = r.combinations[r.combination_index(ci, k, m)];
        std::size_t not_ok = 0;
        for (auto s : comb.status) not_ok += s > 0;
        t.group_starts.push_back(t.rows.size());
        for (int j = 0; j < kNumCriteria; ++j) {
          const auto s = describe(column(comb, j, n));
          t.rows.push_back({r.controllers[ci], r.cases[k], r.motions[m], fmt::format("J{}", j + 1),
                            std::to_string(s.count), std::to_string(not_ok), num(s.mean), num(s.std), num(s.min),
                            num(s.p5), num(s.p50), num(s.p95), num(s.max), num(s.ci95_low), num(s.ci95_high)});
        }
      }
    }
  }
  if (format != TableFormat::kLatex) {
    out.push_back(std::move(t));
    return out;
  }
  // LaTeX: the paper's layout, one table per motion; then the nominal sample's values.
  const bool has_nominal = n > 0 && r.nominal[0] == 1;
  for (int kind = 0; kind < (has_nominal ? 2 : 1); ++kind) {
    for (std::size_t m = 0; m < r.motions.size(); ++m) {
      Table p;
      p.title = kind == 0 ? fmt::format("Mean $\\pm$ standard deviation of the evaluation criteria over {} samples, {}", n, r.motions[m])
                          : fmt::format("Evaluation criteria on the nominal plant, {}", r.motions[m]);
      p.label = fmt::format("tab:{}-{}-{}", r.study_name, r.motions[m], kind == 0 ? "mean" : "nominal");
      p.headers = {"Case", "Controller"};
      p.numeric = {false, false};
      for (int j = 0; j < kNumCriteria; ++j) {
        p.headers.push_back(j_header(j, TableFormat::kLatex));
        p.numeric.push_back(true);
      }
      for (std::size_t k = 0; k < r.cases.size(); ++k) {
        p.group_starts.push_back(p.rows.size());
        for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
          const auto& comb = r.combinations[r.combination_index(ci, k, m)];
          std::vector<std::string> row = {ci == 0 ? r.cases[k] : "", r.controllers[ci]};
          for (int j = 0; j < kNumCriteria; ++j) {
            if (kind == 1) {
              row.push_back(num(comb.criteria[static_cast<std::size_t>(j)], j == 0 ? 1 : 2));
            } else {
              const auto s = describe(column(comb, j, n));
              row.push_back(num(s.mean, j == 0 ? 1 : 2) + " $\\pm$ " + num(s.std, j == 0 ? 1 : 2));
            }
          }
          p.rows.push_back(row);
        }
      }
      out.push_back(std::move(p));
    }
  }
  out.push_back(std::move(t));
  return out;
}

std::vector<Table> comparison_tables(const ResultsFile& r, const std::string& a, const std::string& b) {
  const std::size_t ia = index_of(r.controllers, a, "controller");
  const std::size_t ib = index_of(r.controllers, b, "controller");
  Table t;
  t.title = fmt::format("Paired comparison {} vs {} over {} samples (lower J is better)", a, b, r.num_samples);
  t.headers = {"case", "motion", "J", "pairs", "share " + a + " better", "mean " + a + " - " + b, "CI95 low", "CI95 high"};
  t.numeric = {false, false, false, true, true, true, true, true};
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    for (std::size_t m = 0; m < r.motions.size(); ++m) {
      t.group_starts.push_back(t.rows.size());
      const auto& ca = r.combinations[r.combination_index(ia, k, m)];
      const auto& cb = r.combinations[r.combination_index(ib, k, m)];
      for (int j = 0; j < kNumCriteria; ++j) {
        const auto c = compare_paired(column(ca, j, r.num_samples), column(cb, j, r.num_samples));
        t.rows.push_back({r.cases[k], r.motions[m], fmt::format("J{}", j + 1), std::to_string(c.count),
                          num(c.share_a_better), num(c.mean_difference, 4), num(c.ci95_low, 4), num(c.ci95_high, 4)});
      }
    }
  }
  return {t};
}

std::string export_csv(const ResultsFile& r) {
  std::string out = "sample,controller,case,motion";
  for (const auto& p : r.parameter_names) out += "," + p;
  for (int j = 1; j <= kNumCriteria; ++j) out += fmt::format(",J{}", j);
  out += ",status\n";
  const std::size_t np = r.parameter_names.size();
  for (std::uint64_t i = 0; i < r.num_samples; ++i) {
    for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
      for (std::size_t k = 0; k < r.cases.size(); ++k) {
        for (std::size_t m = 0; m < r.motions.size(); ++m) {
          const auto& comb = r.combinations[r.combination_index(ci, k, m)];
          out += fmt::format("{},{},{},{}", i, r.controllers[ci], r.cases[k], r.motions[m]);
          for (std::size_t p = 0; p < np; ++p) out += fmt::format(",{}", r.sample_values[i * np + p]);
          for (int j = 0; j < kNumCriteria; ++j) out += fmt::format(",{}", comb.criteria[i * kNumCriteria + static_cast<std::size_t>(j)]);
          out += "," + status_name(comb.status[i]) + "\n";
        }
      }
    }
  }
  return out;
}

}  // namespace rths
