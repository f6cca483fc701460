// Tables and the statistics behind them: Wilcoxon's signed-rank test against enumeration,
// the median's order-statistic interval, exceedance with runs that did not finish, full
// precision in CSV and JSON, and LaTeX escaping.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "rths/error.hpp"
#include "rths/io/table.hpp"
#include "rths/stats/statistics.hpp"
#include "rths/stats/summary.hpp"

using namespace rths;

namespace {

/// Two-sided p of W+ by enumerating all 2^n sign assignments of the (mid)ranks of |d|:
/// P(|W − E W| ≥ |w − E W|), the definition, computed independently of the counting recursion.
double enumerated_p(const std::vector<double>& d) {
  std::vector<double> mag;
  for (double x : d) {
    if (x != 0.0) mag.push_back(std::fabs(x));
  }
  const std::size_t n = mag.size();
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n; ++i) {
    double less = 0, equal = 0;
    for (std::size_t j = 0; j < n; ++j) {
      less += mag[j] < mag[i];
      equal += mag[j] == mag[i];
    }
    rank[i] = less + (equal + 1.0) / 2.0;
  }
  double w = 0.0, total_rank = 0.0;
  std::size_t k = 0;
  for (double x : d) {
    if (x == 0.0) continue;
    w += x > 0 ? rank[k] : 0.0;
    total_rank += rank[k++];
  }
  const double mean = total_rank / 2.0;
  std::uint64_t extreme = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += (mask >> i) & 1 ? rank[i] : 0.0;
    extreme += std::fabs(s - mean) >= std::fabs(w - mean) - 1e-9;
  }
  return static_cast<double>(extreme) / static_cast<double>(std::uint64_t{1} << n);
}

}  // namespace

TEST_CASE("Wilcoxon signed-rank: exact p equals enumeration, and normal approximation with ties as the formula") {
  // All ten differences positive: W+ = 55, p = 2 / 2^10.
  const std::vector<double> up = {0.3, 1.2, 0.5, 2.2, 0.9, 1.7, 0.1, 3.0, 0.7, 1.1};
  const auto all_up = wilcoxon_signed_rank(up);
  CHECK(all_up.exact);
  CHECK(all_up.w_plus == 55.0);
  CHECK(all_up.p_value == 2.0 / 1024.0);

  const std::vector<double> mixed = {1.83, -0.49, 0.32, 2.97, -1.12, 0.66, 1.41, -0.08, 2.10, 0.95, -1.60, 0.27, 0.0, 1.05};
  const auto m = wilcoxon_signed_rank(mixed);
  CHECK(m.exact);
  CHECK(m.nonzero == 13);  // the zero is dropped
  CHECK(m.p_value == Approx(enumerated_p(mixed)).epsilon(1e-12));

  // Ties: normal approximation, z = (|W+ − n(n+1)/4| − 1/2) / sqrt(n(n+1)(2n+1)/24 − Σ(t³ − t)/48).
  const std::vector<double> tied = {1, 1, -1, 2, 2, 2, -2, 3, 3, 4, -4, 5, 5, 5, 6, 7, -7, 8, 9, 9};
  const auto t = wilcoxon_signed_rank(tied);
  CHECK_FALSE(t.exact);
  // |d| groups: 1×3 (ranks 1-3 → 2), 2×4 (4-7 → 5.5), 3×2 (8.5), 4×2 (10.5), 5×3 (13), 6 (15),
  // 7×2 (16.5), 8 (18), 9×2 (19.5); negatives: 1, 2, 4, 7 → W− = 2 + 5.5 + 10.5 + 16.5 = 34.5.
  CHECK(t.w_plus == 210.0 - 34.5);
  const double n = 20, ties = (27 - 3) + (64 - 4) + 4 * (8 - 2) + (27 - 3);  // threes: 1, 5; four: 2; pairs: 3, 4, 7, 9
  const double z = (std::fabs(t.w_plus - n * (n + 1) / 4) - 0.5) / std::sqrt(n * (n + 1) * (2 * n + 1) / 24 - ties / 48);
  CHECK(t.p_value == Approx(std::erfc(z / std::sqrt(2.0))).epsilon(1e-9));
  // The approximation is close to the exact permutation p of the same midranks.
  CHECK(t.p_value == Approx(enumerated_p(tied)).margin(0.01));

  // Beyond the exact limit without ties: the normal approximation, close to the exact value.
  std::vector<double> large;
  for (int i = 1; i <= 60; ++i) large.push_back((i % 3 == 0 ? -1.0 : 1.0) * (i + 0.25 * (i % 7)));
  const auto l = wilcoxon_signed_rank(large);
  CHECK_FALSE(l.exact);
  CHECK(l.p_value > 0.0);
  CHECK(l.p_value < 1.0);
  CHECK(std::isnan(wilcoxon_signed_rank(std::vector<double>{0.0, 0.0}).p_value));
}

TEST_CASE("the median's 95 % interval is the sign test's order statistics") {
  std::vector<double> v;
  for (int i = 64; i >= 1; --i) v.push_back(i);
  // Binomial(64, 1/2): P(B ≤ 23) = 0.0164 ≤ 0.025 < P(B ≤ 24) = 0.0300 → [x_(24), x_(41)].
  const auto m = median_interval_95(v);
  CHECK(m.median == 32.5);
  CHECK(m.low == 24.0);
  CHECK(m.high == 41.0);
  // n = 6: P(B ≤ 0) = 1/64 → [min, max]; n = 5: 1/32 > 0.025 → no interval.
  const auto six = median_interval_95(std::vector<double>{3, 1, 2, 6, 5, 4});
  CHECK(six.low == 1.0);
  CHECK(six.high == 6.0);
  CHECK(std::isnan(median_interval_95(std::vector<double>{1, 2, 3, 4, 5}).low));
}

TEST_CASE("CSV and JSON carry every double to the bit and counts as integers") {
  const std::vector<double> values = {0.1 + 0.2, 1.0 / 3.0, 1e-300, -2.5e17, 36.123456789012345, 5e-324};
  Table t;
  t.title = "round trip";
  t.headers = {"label", "n", "value"};
  for (double v : values) t.rows.push_back({"x", Cell::integer(64), Cell::number(v, 3)});
  t.rows.push_back({"nan", Cell::integer(0), Cell::number(std::nan(""), 3)});

  const auto json = nlohmann::json::parse(render({t}, TableFormat::kJson));
  REQUIRE(json.size() == 1);
  const auto& rows = json[0]["rows"];
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(rows[i]["n"].is_number_integer());
    CHECK(rows[i]["n"].get<std::int64_t>() == 64);
    CHECK(std::bit_cast<std::uint64_t>(rows[i]["value"].get<double>()) == std::bit_cast<std::uint64_t>(values[i]));
  }
  CHECK(rows[values.size()]["value"].is_null());

  std::istringstream csv(render({t}, TableFormat::kCsv));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "label,n,value");
  for (double v : values) {
    std::getline(csv, line);
    const auto last = line.rfind(',');
    CHECK(line.substr(0, last) == "x,64");
    CHECK(std::bit_cast<std::uint64_t>(std::strtod(line.c_str() + last + 1, nullptr)) == std::bit_cast<std::uint64_t>(v));
  }
  // Text rounds for reading.
  CHECK_THAT(render({t}, TableFormat::kText), Catch::Contains("0.300") && Catch::Contains("0.333"));
}

TEST_CASE("LaTeX escapes user text and says which packages it needs") {
  Table t;
  t.title = "Study PI_P 50% & #1 {x} ~ $y$ ± 2 > 1 < 3 | 4";
  t.headers = {"controller", "J4 (%)"};
  t.rows.push_back({"PI_P 50%", Cell::number(-1.5, 1)});
  t.rows.push_back({"a\\b^c", Cell::plus_minus(2.25, 0.5, 2)});
  const std::string latex = render({t}, TableFormat::kLatex);
  CHECK(latex.rfind("% requires: booktabs\n", 0) == 0);
  CHECK_THAT(latex, Catch::Contains("Study PI\\_P 50\\% \\& \\#1 \\{x\\} \\textasciitilde{} \\$y\\$ $\\pm$ 2 \\textgreater{} 1 "
                                    "\\textless{} 3 \\textbar{} 4"));
  CHECK_THAT(latex, Catch::Contains("PI\\_P 50\\% & $-$1.5"));
  CHECK_THAT(latex, Catch::Contains("a\\textbackslash{}b\\textasciicircum{}c & $2.25 \\pm 0.50$"));
  CHECK_THAT(latex, Catch::Contains("J4 (\\%)"));
  // Past kLatexFloatRows rows: a longtable, and the package list says so.
  for (int i = 0; i < 50; ++i) t.rows.push_back({"row", Cell::number(i, 0)});
  const std::string long_latex = render({t}, TableFormat::kLatex);
  CHECK(long_latex.rfind("% requires: booktabs, longtable\n", 0) == 0);
  CHECK_THAT(long_latex, Catch::Contains("\\begin{longtable}") && Catch::Contains("(continued)"));
}

TEST_CASE("decimals follow the uncertainty's first significant digit") {
  CHECK(decimals_for_uncertainty(0.035) == 2);
  CHECK(decimals_for_uncertainty(0.35) == 1);
  CHECK(decimals_for_uncertainty(3.5) == 0);
  CHECK(decimals_for_uncertainty(350.0) == 0);
  CHECK(decimals_for_uncertainty(0.0, 4) == 4);
  CHECK(decimals_for_uncertainty(std::nan(""), 2) == 2);
}

TEST_CASE("exceedance counts runs above the threshold, and runs that did not finish as above") {
  ResultsFile r;
  r.study_name = "exceed";
  r.method = "monte-carlo";
  r.seed = 5;
  r.controllers = {"A"};
  r.controller_types = {"pi-p"};
  r.cases = {"1"};
  r.motions = {"m"};
  r.num_samples = 8;
  r.parameter_names = {"a3", "beta1", "beta2", "ke"};
  r.sample_values.assign(8 * 4, 1.0);
  r.nominal.assign(8, 0);
  r.allocate_runs();
  const double j4[] = {5.0, 12.0, 9.9, 10.0, 15.0, 1.0};
  for (std::uint64_t i = 0; i < 6; ++i) {
    RunRecord rec;
    rec.criteria.j.fill(1.0);
    rec.criteria[3] = j4[i];
    rec.status = i == 4 ? RunStatus::kForceLimit : RunStatus::kOk;
    r.store(0, i, rec);
  }
  RunRecord diverged;
  diverged.status = RunStatus::kDiverged;
  diverged.criteria.j.fill(std::nan(""));
  r.store(0, 6, diverged);  // sample 7 stays pending
  r.complete = false;
  const auto tables = exceedance_tables(r, {parse_threshold("J4=10")});
  REQUIRE(tables.size() == 1);
  REQUIRE(tables[0].rows.size() == 1);
  const auto& row = tables[0].rows[0];
  CHECK(row[5].count == 7);  // done: pending left out
  CHECK(row[6].count == 3);  // 12, 15 (force limit, finished) and the diverged run; 10.0 is not above
  CHECK(row[7].value == Approx(3.0 / 7.0));
  const auto ci = clopper_pearson_interval(3, 7);
  CHECK(row[8].value == ci.low);
  CHECK(row[9].value == ci.high);
  CHECK(tables[0].partial);
  CHECK_THAT(tables[0].title, Catch::Contains("partial: 7 of 8 runs") && Catch::Contains("count as above"));
  const auto json = nlohmann::json::parse(render(tables, TableFormat::kJson));
  CHECK(json[0]["partial"] == true);
  for (const char* key : {"controller", "case", "motion", "J", "threshold", "n", "above", "share above", "CI95 low", "CI95 high"}) {
    INFO(key);
    CHECK(json[0]["rows"][0].contains(key));
  }
  CHECK(json[0]["rows"][0]["J"] == "J4");
  CHECK(json[0]["rows"][0]["threshold"] == 10.0);

  CHECK_THROWS_WITH(parse_threshold("J10=3"), Catch::Contains("--threshold 'J10=3'"));
  CHECK_THROWS_WITH(parse_threshold("J4=ten"), Catch::Contains("not a finite number"));
  CHECK_THROWS_WITH(parse_threshold("J4"), Catch::Contains("expected CRITERION=VALUE with a criterion J1 ... J9"));
}

TEST_CASE("p-values below 1e-16 print as a bound, and CSV keeps the value") {
  // 3.33e-165 (a Wilcoxon test over 1,000 pairs) is no precision any test statistic supports,
  // and its $3.33\cdot 10^{-165}$ made the comparison table overflow the page.
  const Cell tiny = Cell::p_value(3.33e-165);
  CHECK(tiny.display(TableFormat::kText) == "< 1e-16");
  CHECK(tiny.display(TableFormat::kMarkdown) == "< 1e-16");
  CHECK(tiny.display(TableFormat::kLatex) == "$<10^{-16}$");
  CHECK(std::bit_cast<std::uint64_t>(std::strtod(tiny.display(TableFormat::kCsv).c_str(), nullptr)) ==
        std::bit_cast<std::uint64_t>(3.33e-165));
  CHECK(Cell::p_value(0.0).display(TableFormat::kText) == "< 1e-16");
  const Cell small = Cell::p_value(2.5e-7);
  CHECK(small.display(TableFormat::kText) == "2.50e-07");
  CHECK(small.display(TableFormat::kLatex) == "$2.50\\cdot 10^{-7}$");
  CHECK(Cell::p_value(1e-16).display(TableFormat::kText) == "1.00e-16");
  CHECK(Cell::p_value(std::nan("")).display(TableFormat::kText) == "nan");
}
