// `rths summary --rank`: the ranking of a small study's controllers against a hand computation
// from `rths export`'s exact per-run numbers (means, Student-t intervals with tabulated
// quantiles, type-7 percentiles, the paired-t interval to the next controller).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign_fixture.hpp"

namespace {

using rths::test::run_cli;

using rths::test::slurp;

/// t(0.975, dof) for the few dof this test meets (tables of the Student t distribution).
double t975(int dof) {
  static const std::map<int, double> t = {{9, 2.262157162740992}, {10, 2.228138851964938}, {11, 2.200985160082949}};
  REQUIRE(t.count(dof) == 1);
  return t.at(dof);
}

struct Run {
  std::string controller, case_name, status;
  double j4;
};

}  // namespace

TEST_CASE("rths summary --rank orders the controllers as a hand computation from the exported runs does") {
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml")
      << rths::test::small_study(dir, 11, 6.0, "[controllers.AMB]\ntype = \"amb\"\n[controllers.ASMC]\ntype = \"asmc\"\n");
  const std::string study = (dir.path() / "study.toml").string(), h5 = (dir.path() / "r.h5").string();
  REQUIRE(run_cli("run " + study + " --threads 2 --progress none --output " + h5) == 0);
  const auto csv = dir.path() / "r.csv", json = dir.path() / "rank.json", p95 = dir.path() / "p95.json";
  REQUIRE(run_cli("export " + h5 + " -o " + csv.string()) == 0);
  REQUIRE(run_cli("summary " + h5 + " --rank J4 --format json", json.string()) == 0);
  REQUIRE(run_cli("summary " + h5 + " --rank J4 --rank-by p95 --format json", p95.string()) == 0);

  // The runs: sample,controller,case,motion,a3,beta1,beta2,ke,J1..J9,status, the margins.
  std::vector<Run> runs;
  std::map<std::string, std::map<std::string, std::map<int, double>>> j4;  // case → controller → sample → J4
  std::istringstream lines(slurp(csv));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    REQUIRE(f.size() == 26);  // then force_margin, peak_command, command_margin, stability_margin, delay_margin_ms,
                              // margin_basis, delay_tolerance_ms, delay_tolerance_capped
    if (f[17] == "ok") j4[f[2]][f[1]][std::stoi(f[0])] = std::stod(f[11]);
  }
  REQUIRE(j4.size() == 2);

  const auto ranked = nlohmann::json::parse(slurp(json))[0]["rows"];
  const auto ranked_p95 = nlohmann::json::parse(slurp(p95))[0]["rows"];
  REQUIRE(ranked.size() == 8);  // 2 cases x 4 controllers
  std::size_t row = 0;
  for (const auto& [case_name, by_controller] : j4) {
    // Mean and Student-t interval of each controller, then the order.
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [c, samples] : by_controller) {
      double sum = 0.0;
      for (const auto& [i, v] : samples) sum += v;
      order.emplace_back(sum / static_cast<double>(samples.size()), c);
    }
    std::sort(order.begin(), order.end());
    for (std::size_t k = 0; k < order.size(); ++k, ++row) {
      const auto& r = ranked[row];
      const auto& samples = by_controller.at(order[k].second);
      INFO("case " << case_name << ", rank " << k + 1 << ": " << order[k].second);
      CHECK(r["case"] == case_name);
      CHECK(r["rank"] == k + 1);
      CHECK(r["controller"] == order[k].second);
      CHECK(r["mean J4"].get<double>() == Approx(order[k].first).epsilon(1e-12));
      const double n = static_cast<double>(samples.size());
      double ss = 0.0;
      for (const auto& [i, v] : samples) ss += (v - order[k].first) * (v - order[k].first);
      const double half = t975(static_cast<int>(n) - 1) * std::sqrt(ss / (n - 1.0) / n);
      CHECK(r["CI95 low"].get<double>() == Approx(order[k].first - half).epsilon(1e-9));
      CHECK(r["CI95 high"].get<double>() == Approx(order[k].first + half).epsilon(1e-9));
      CHECK(r["failure share"].get<double>() == Approx(1.0 - n / 12.0).margin(1e-12));
      // p95, type 7.
      std::vector<double> v;
      for (const auto& [i, x] : samples) v.push_back(x);
      std::sort(v.begin(), v.end());
      const double h = (n - 1.0) * 0.95;
      const auto lo = static_cast<std::size_t>(std::floor(h));
      const double q = lo + 1 < v.size() ? v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]) : v[lo];
      bool found = false;
      for (std::size_t m = row - k; m < row - k + order.size(); ++m) {
        if (ranked_p95[m]["controller"] == order[k].second) {
          found = true;
          CHECK(ranked_p95[m]["p95 J4"].get<double>() == Approx(q).epsilon(1e-12));
        }
      }
      CHECK(found);
      // The paired-t interval of the difference to the next controller, over the samples both finished.
      if (k + 1 == order.size()) {
        CHECK(r["significant"] == "-");
        continue;
      }
      const auto& next = by_controller.at(order[k + 1].second);
      std::vector<double> d;
      for (const auto& [i, x] : samples) {
        if (next.count(i)) d.push_back(x - next.at(i));
      }
      double dm = 0.0;
      for (double x : d) dm += x;
      dm /= static_cast<double>(d.size());
      double dss = 0.0;
      for (double x : d) dss += (x - dm) * (x - dm);
      const double dn = static_cast<double>(d.size());
      const double dhalf = t975(static_cast<int>(dn) - 1) * std::sqrt(dss / (dn - 1.0) / dn);
      CHECK(r["diff to next"].get<double>() == Approx(dm).epsilon(1e-9));
      CHECK(r["diff CI95 low"].get<double>() == Approx(dm - dhalf).epsilon(1e-9));
      CHECK(r["diff CI95 high"].get<double>() == Approx(dm + dhalf).epsilon(1e-9));
      CHECK(r["significant"] == ((dm + dhalf < 0.0 || dm - dhalf > 0.0) ? "yes" : "no"));
    }
  }
  // A margin ranks higher first; an unknown quantity is refused with the names.
  const auto margin = dir.path() / "margin.json";
  REQUIRE(run_cli("summary " + h5 + " --rank force_margin --format json", margin.string()) == 0);
  const auto m = nlohmann::json::parse(slurp(margin))[0]["rows"];
  CHECK(m[0]["mean force_margin"].get<double>() >= m[1]["mean force_margin"].get<double>());
  CHECK(run_cli("summary " + h5 + " --rank J10") == 2);
  // LaTeX of the ranking is a table (compiled by tests/latex_test.sh).
  const auto tex = dir.path() / "rank.tex";
  REQUIRE(run_cli("summary " + h5 + " --rank J2 --format latex", tex.string()) == 0);
  CHECK(slurp(tex).find("\\begin{tabular}") != std::string::npos);
}
