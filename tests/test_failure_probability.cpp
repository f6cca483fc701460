// The reliability estimators on analytic limit states in standard normal space, through the
// same code the engine's model runs (LimitStateModel): subset simulation's mean over independent
// repetitions against the exact P_f and its reported CoV against the repetitions' spread; FORM's
// β of a linear limit state; Monte Carlo's exact interval; the worst case in a box; failure
// events and their margins.
#include <catch2/catch.hpp>
#include <algorithm>
#include <set>
#include <cmath>
#include <vector>
#include <functional>
#include <limits>

#include "rths/error.hpp"
#include "rths/reliability/design_point.hpp"
#include "rths/study/failure_event.hpp"
#include "rths/reliability/monte_carlo.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/reliability/standard_normal.hpp"
#include "rths/reliability/subset_simulation.hpp"
#include "rths/reliability/worst_case.hpp"
#include "rths/stats/counter_random.hpp"

using namespace rths;

namespace {

/// g(u) = f(u) for d variables, counting its evaluations and the calls (batches).
class AnalyticModel final : public LimitStateModel {
 public:
  AnalyticModel(std::size_t d, std::function<double(const double*)> f) : d_(d), f_(std::move(f)) {}
  std::size_t dimension() const override { return d_; }
  void evaluate(std::span<const double> u, std::span<double> g) override {
    REQUIRE(u.size() == g.size() * d_);
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = f_(u.data() + i * d_);
    evaluations += g.size();
    ++calls;
  }
  std::uint64_t evaluations = 0, calls = 0;

 private:
  std::size_t d_;
  std::function<double(const double*)> f_;
};

/// β − (u1 + … + ud)/√d: P_f = Φ(−β) exactly.
AnalyticModel linear(double beta, std::size_t d) {
  return AnalyticModel(d, [beta, d](const double* u) {
    double s = 0.0;
    for (std::size_t k = 0; k < d; ++k) s += u[k];
    return beta - s / std::sqrt(static_cast<double>(d));
  });
}

struct Repetitions {
  double mean = 0.0, spread = 0.0, mean_reported_cov = 0.0;
};

Repetitions repeat_subset(const std::function<AnalyticModel()>& make, int count, const SubsetOptions& base) {
  std::vector<double> p, cov;
  for (int i = 0; i < count; ++i) {
    SubsetOptions o = base;
    o.seed = 1000 + static_cast<std::uint64_t>(i) * 7919;
    AnalyticModel m = make();
    const SubsetResult r = subset_simulation(m, o);
    REQUIRE(r.converged);
    REQUIRE(r.runs == m.evaluations);
    p.push_back(r.probability);
    cov.push_back(r.cov);
  }
  Repetitions out;
  for (double x : p) out.mean += x / count;
  for (double x : p) out.spread += (x - out.mean) * (x - out.mean) / (count - 1);
  out.spread = std::sqrt(out.spread);
  for (double c : cov) out.mean_reported_cov += c / count;
  return out;
}

void check_subset(const std::function<AnalyticModel()>& make, double exact) {
  const int count = 50;
  SubsetOptions o;
  o.samples_per_level = 1000;
  o.conditional_probability = 0.1;
  const Repetitions rep = repeat_subset(make, count, o);
  const double standard_error = rep.spread / std::sqrt(static_cast<double>(count));
  INFO("exact " << exact << ", mean " << rep.mean << ", spread " << rep.spread << ", mean reported CoV "
                << rep.mean_reported_cov << ", CoV of the repetitions " << rep.spread / rep.mean);
  CHECK(std::fabs(rep.mean - exact) <= 3.0 * standard_error);
  const double ratio = rep.mean_reported_cov / (rep.spread / rep.mean);
  CHECK(ratio >= 1.0 / 1.5);
  CHECK(ratio <= 1.5);
}

}  // namespace

TEST_CASE("subset simulation on a linear limit state with beta = 3.5: 50 repetitions") {
  check_subset([] { return linear(3.5, 2); }, normal_upper_tail(3.5));  // 2.33e-4
}

TEST_CASE("subset simulation on a linear limit state with beta = 4.5: 50 repetitions") {
  check_subset([] { return linear(4.5, 2); }, normal_upper_tail(4.5));  // 3.40e-6
}

TEST_CASE("subset simulation on a series system of two linear limit states: 50 repetitions") {
  // g = min(3.5 − u1, 3.5 − u2) with independent u: P_f = 1 − (1 − Φ(−3.5))².
  const double q = normal_upper_tail(3.5);
  check_subset([] { return AnalyticModel(2, [](const double* u) { return std::min(3.5 - u[0], 3.5 - u[1]); }); },
               1.0 - (1.0 - q) * (1.0 - q));
}

TEST_CASE("subset simulation: the same seed gives the same bits however the model is called") {
  SubsetOptions o;
  o.samples_per_level = 200;
  o.seed = 42;
  AnalyticModel a = linear(3.0, 3), b = linear(3.0, 3);
  const SubsetResult ra = subset_simulation(a, o), rb = subset_simulation(b, o);
  CHECK(ra.probability == rb.probability);
  CHECK(ra.levels.size() == rb.levels.size());
  // Chains advance in lockstep: one call per chain step, N·p0 points each.
  CHECK(a.calls == 1 + (ra.levels.size() - 1) * 9);
  for (std::size_t j = 1; j < ra.levels.size(); ++j) {
    CHECK(ra.levels[j].acceptance_rate > 0.1);
    CHECK(ra.levels[j].acceptance_rate < 1.0);
    CHECK(ra.levels[j].threshold < ra.levels[j - 1].threshold);
  }
  CHECK(ra.levels.back().threshold == 0.0);
}

TEST_CASE("subset options are checked with the key's value named") {
  std::string why;
  SubsetOptions o;
  o.conditional_probability = 0.6;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("conditional_probability = 0.6: expected a value in (0, 0.5]"));
  o = {};
  o.samples_per_level = 0;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("samples_per_level = 0"));
  o = {};
  o.samples_per_level = 1005;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("whole numbers"));
}

TEST_CASE("FORM finds the exact beta and design point of a linear limit state") {
  for (double beta : {2.0, 3.5, -1.5}) {
    AnalyticModel m = linear(beta, 3);
    const DesignPointResult r = design_point(m, {});
    INFO("beta " << beta << " found " << r.beta << " after " << r.runs << " runs: " << r.message);
    CHECK(r.beta == Approx(beta).margin(1e-4));
    CHECK(r.probability == Approx(normal_upper_tail(beta)).epsilon(1e-3));
    for (double x : r.u) CHECK(x == Approx(beta / std::sqrt(3.0)).margin(1e-3));
  }
}

TEST_CASE("Monte Carlo: its exact interval covers the truth, zero failures give the one-sided bound") {
  AnalyticModel m = linear(2.0, 2);
  MonteCarloOptions o;
  o.samples = 20000;
  o.batch = 3000;
  const MonteCarloResult r = monte_carlo(m, o);
  CHECK(r.runs == 20000);
  CHECK(m.calls == 7);
  CHECK(r.cov == Approx(std::sqrt((1 - r.probability) / (20000 * r.probability))));
  // The exact 95 % interval covers P_f = Φ(−2) in at least 34 of 40 independent estimates
  // (expected: 38 or more; Clopper–Pearson is conservative).
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    AnalyticModel each = linear(2.0, 2);
    o.samples = 2000;
    o.seed = seed;
    const MonteCarloResult e = monte_carlo(each, o);
    covered += e.ci95_low <= normal_upper_tail(2.0) && normal_upper_tail(2.0) <= e.ci95_high;
  }
  CHECK(covered >= 34);
  AnalyticModel safe = linear(10.0, 2);
  o.samples = 1000;
  const MonteCarloResult none = monte_carlo(safe, o);
  CHECK(none.failures == 0);
  CHECK(none.upper95 == Approx(1.0 - std::pow(0.05, 1.0 / 1000.0)));
}

TEST_CASE("the worst case in a box is its corner for a linear limit state") {
  AnalyticModel m = linear(10.0, 2);
  WorstCaseOptions o;
  o.half_width = 3.0;
  const WorstCaseResult r = worst_case(m, o);
  REQUIRE(r.u.size() == 2);
  CHECK(r.u[0] == Approx(3.0).margin(1e-3));
  CHECK(r.u[1] == Approx(3.0).margin(1e-3));
  CHECK(r.g == Approx(10.0 - 6.0 / std::sqrt(2.0)).margin(1e-3));
  CHECK(r.runs <= o.budget);
}

TEST_CASE("failure events parse, and their margins are positive exactly when the event did not happen") {
  std::string why;
  const auto j4 = parse_failure_event("J4 > 20", &why);
  REQUIRE(j4);
  const auto fm = parse_failure_event(" force_margin < 0.1 ", &why);
  REQUIRE(fm);
  const auto not_ok = parse_failure_event("not-ok", &why);
  REQUIRE(not_ok);
  CHECK(j4->text() == "J4 > 20");
  CHECK(fm->text() == "force_margin < 0.1");
  RunRecord ok;
  ok.criteria[3] = 10.0;
  ok.force_margin = 0.3;
  CHECK(j4->margin(ok) == Approx(0.5));
  CHECK(fm->margin(ok) == Approx(0.2));
  CHECK(not_ok->margin(ok) == Approx(0.3));
  const FailureEvent events[] = {*j4, *fm, *not_ok};
  CHECK(limit_state_value(events, ok) == Approx(0.2));
  RunRecord limit = ok;
  limit.status = RunStatus::kForceLimit;
  limit.force_margin = -0.01;
  CHECK(not_ok->margin(limit) <= 0.0);
  RunRecord diverged;
  diverged.status = RunStatus::kDiverged;
  diverged.force_margin = -1.5;
  diverged.criteria[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK(j4->margin(diverged) <= -1.0);
  RunRecord error_at_end = ok;  // an error after the last tick: a positive force margin, still a failure
  error_at_end.status = RunStatus::kError;
  CHECK(not_ok->margin(error_at_end) == 0.0);
  for (const char* bad : {"J4 < 20", "force_margin > 0.1", "J4 > 0", "J4 > x", "J12 > 3", "speed < 3", "J4"}) {
    INFO(bad);
    CHECK_FALSE(parse_failure_event(bad, &why));
    CHECK_FALSE(why.empty());
  }
}

TEST_CASE("stability events: unstable, stability_margin and delay_margin_ms thresholds, and not-ok graded by stability") {
  std::string why;
  const auto unstable = parse_failure_event("unstable", &why);
  const auto sigma = parse_failure_event("stability_margin < 5", &why);
  const auto delay = parse_failure_event("delay_margin_ms < 1", &why);
  const auto not_ok = parse_failure_event("not-ok", &why);
  REQUIRE(unstable);
  REQUIRE(sigma);
  REQUIRE(delay);
  CHECK(unstable->text() == "unstable");
  CHECK(sigma->text() == "stability_margin < 5");
  CHECK(delay->text() == "delay_margin_ms < 1");
  RunRecord r;
  r.force_margin = 0.45;
  r.stability_margin_per_s = 0.7;
  r.delay_margin_ms = 1.5;
  CHECK(unstable->margin(r) == Approx(0.15));  // 1.5 ms of a 10 ms grade
  CHECK(sigma->margin(r) == Approx(-4.3));
  CHECK(delay->margin(r) == Approx(0.5));
  CHECK(not_ok->margin(r) == Approx(kNotOkStabilityFloor + 0.15));  // nearer instability than the force limit
  r.delay_margin_ms = 8.0;
  CHECK(not_ok->margin(r) == Approx(0.45));  // nearer the force limit
  // Unstable: the event happened; an ok run (too short to reach the limit) stays a success for not-ok.
  r.stability_margin_per_s = -0.5;
  r.delay_margin_ms = 0.0;
  CHECK(unstable->margin(r) == Approx(-0.5));
  CHECK(not_ok->margin(r) > 0.0);
  CHECK(not_ok->margin(r) < kNotOkStabilityFloor);
  CHECK(not_ok->margin(r) == Approx(kNotOkStabilityFloor / (1.0 + 0.5 / kNotOkStabilityFloor)));
  RunRecord deeper = r;
  deeper.stability_margin_per_s = -3.0;
  CHECK(not_ok->margin(deeper) < not_ok->margin(r));
  // Continuous at the boundary from the stable side: the grade goes to 0 with the delay margin.
  r.stability_margin_per_s = 1e-6;
  r.delay_margin_ms = 1e-4;
  CHECK(unstable->margin(r) == Approx(1e-5));
  // An infinite delay margin: never unstable by delay.
  r.stability_margin_per_s = 0.7;
  r.delay_margin_ms = std::numeric_limits<double>::infinity();
  CHECK(delay->margin(r) > 1e300);
  CHECK(not_ok->margin(r) == Approx(0.45));
  // No stability margins (a file before them, a failed analysis): the one NaN rule, −1, for the
  // events that need them; not-ok falls back to the force margin.
  RunRecord none;
  none.force_margin = 0.3;
  CHECK(unstable->margin(none) == -1.0);
  CHECK(sigma->margin(none) == -1.0);
  CHECK(not_ok->margin(none) == Approx(0.3));
}

TEST_CASE("subset simulation's streams: adjacent seeds share no draws, and bad options are refused by the estimator") {
  // Seed s's acceptance uniforms were seed s + 1's proposal normals' words (keys seed + 1,
  // seed + 2): now each purpose's key is stream_key(seed, purpose), distinct over seeds and purposes.
  std::set<std::uint64_t> keys;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    for (const char* purpose : {"subset:start", "subset:proposal", "subset:accept", "monte-carlo:points"}) {
      keys.insert(stream_key(seed, purpose));
    }
  }
  CHECK(keys.size() == 8000);
  // And two adjacent seeds' estimates share no evaluated point.
  std::vector<std::vector<double>> points(2);
  for (int k = 0; k < 2; ++k) {
    AnalyticModel m(2, [&](const double* u) {
      points[static_cast<std::size_t>(k)].push_back(u[0]);
      return 2.5 - u[0];
    });
    SubsetOptions o;
    o.samples_per_level = 100;
    o.seed = 11 + static_cast<std::uint64_t>(k);
    (void)subset_simulation(m, o);
  }
  std::sort(points[1].begin(), points[1].end());
  std::size_t shared = 0;
  for (double x : points[0]) shared += std::binary_search(points[1].begin(), points[1].end(), x);
  CHECK(shared < points[0].size() / 10);  // repeated chain states aside, the draws differ
  AnalyticModel m = linear(2.0, 2);
  SubsetOptions bad;
  bad.conditional_probability = 0.6;
  CHECK_THROWS_WITH(subset_simulation(m, bad), Catch::Contains("conditional_probability = 0.6"));
  MonteCarloOptions mc;
  mc.batch = 0;
  CHECK_THROWS_WITH(monte_carlo(m, mc), Catch::Contains("batch = 0"));
  mc = {};
  mc.samples = 0;
  CHECK_THROWS_WITH(monte_carlo(m, mc), Catch::Contains("samples = 0"));
}

TEST_CASE("replicates: their mean and its CoV, their spread, and a warning when they disagree or one found nothing") {
  ReliabilityEstimate agree;
  agree.replicate_probability = {1.0e-3, 1.1e-3, 0.9e-3};
  agree.replicate_cov = {0.3, 0.3, 0.3};
  combine_replicates(agree);
  CHECK(agree.probability == Approx(1.0e-3));
  // Var of the mean: sum of (0.3 p_i)^2 over 9.
  CHECK(agree.cov == Approx(std::sqrt(0.09 * (1e-6 + 1.21e-6 + 0.81e-6)) / 3.0 / 1.0e-3));  // above 0.1/sqrt(3)
  CHECK(agree.replicate_spread == Approx(0.1));
  CHECK(agree.warning.empty());
  CHECK(agree.beta == Approx(-normal_quantile(1.0e-3)));
  ReliabilityEstimate apart = agree;
  apart.replicate_probability = {1.0e-3, 1.0e-1, 1.0e-3};
  combine_replicates(apart);
  CHECK_THAT(apart.warning, Catch::Contains("disagree beyond their CoVs"));
  ReliabilityEstimate missed = agree;
  missed.replicate_probability = {1.0e-3, 0.0, 1.2e-3};
  missed.replicate_cov = {0.3, std::nan(""), 0.3};
  combine_replicates(missed);
  CHECK_THAT(missed.warning, Catch::Contains("1 of 3 replicates found no failure"));
  CHECK(missed.probability == Approx(2.2e-3 / 3.0));
  // By hand: mean 7.333e-4; deviations 2.667e-4, -7.333e-4, 4.667e-4, sample variance 4.133e-7,
  // spread 6.429e-4 / 7.333e-4 = 0.8767; the mean's CoV 0.8767 / sqrt(3) = 0.5062, above the 0.213
  // of the two replicates that reported a variance (the one without failures adds none).
  CHECK(missed.replicate_spread == Approx(0.8767).epsilon(1e-3));
  CHECK(missed.cov == Approx(0.5062).epsilon(1e-3));
  ReliabilityEstimate one;
  one.replicate_probability = {2e-4};
  one.replicate_cov = {0.25};
  combine_replicates(one);
  CHECK(one.probability == 2e-4);
  CHECK(one.cov == Approx(0.25));
  CHECK(std::isnan(one.replicate_spread));
  CHECK(one.warning.empty());
}

TEST_CASE("FORM on a curved limit state finds the nearest point of g = 0 (the constrained minimum, as OpenTURNS' FORM)") {
  // g(u) = 3 − u1 − 0.15 (u2 − 0.8)²: the design point minimises ‖u‖ on u1 = 3 − 0.15 (u2 − 0.8)²,
  // found here by a dense search along the curve. OpenTURNS 1.20's FORM (Cobyla, from the
  // origin) gives the same point: u* = (2.18753, −1.52731), β = 2.66795. Forward differences of
  // step 0.5 (the scheme before) settled at (2.3406, −1.2967), β = 2.6758: off by 0.23 in u2.
  const auto g = [](const double* u) { return 3.0 - u[0] - 0.15 * (u[1] - 0.8) * (u[1] - 0.8); };
  double best = INFINITY, best_u2 = 0.0;
  for (int i = -400000; i <= 400000; ++i) {
    const double u2 = i * 1e-5, u1 = 3.0 - 0.15 * (u2 - 0.8) * (u2 - 0.8);
    const double n = std::sqrt(u1 * u1 + u2 * u2);
    if (n < best) {
      best = n;
      best_u2 = u2;
    }
  }
  AnalyticModel m(2, g);
  const DesignPointResult r = design_point(m, {});
  INFO("FORM: beta " << r.beta << " at (" << r.u[0] << ", " << r.u[1] << ") after " << r.runs << " runs; " << r.message
                     << "; the nearest point: beta " << best << ", u2 " << best_u2);
  CHECK(r.converged);
  CHECK(r.beta == Approx(best).epsilon(1e-3));
  CHECK(r.u[1] == Approx(best_u2).margin(5e-3));
  CHECK(std::fabs(g(r.u.data())) < 1e-3);
  CHECK(r.beta == Approx(2.66795).epsilon(1e-4));  // OpenTURNS' value
  // Without the refinement (one step of 0.5) central differences are still exact for a quadratic g.
  DesignPointOptions unrefined;
  unrefined.min_step = unrefined.step;
  AnalyticModel m2(2, g);
  CHECK(design_point(m2, unrefined).beta == Approx(best).epsilon(1e-3));
  DesignPointOptions bad;
  bad.min_step = 1.0;
  CHECK_THROWS_WITH(design_point(m2, bad), Catch::Contains("min_step = 1"));
}

TEST_CASE("one rule for NaN limit-state values: a failure in every estimator") {
  // g is NaN (a run without its margin) on a region of probability Φ(−2.5): every estimator counts
  // it as failing, as if g were −1 there.
  const auto nan_region = [](const double* u) { return u[0] > 2.5 ? std::nan("") : 1.0 + 0.01 * u[1]; };
  std::uint64_t nans = 0;
  AnalyticModel mc_model(2, [&](const double* u) {
    const double g = nan_region(u);
    nans += std::isnan(g);
    return g;
  });
  MonteCarloOptions mc;
  mc.samples = 40000;
  const double p = normal_upper_tail(2.5);
  const auto m = monte_carlo(mc_model, mc);
  CHECK(nans > 100);
  CHECK(m.failures == nans);  // exactly the NaN points
  AnalyticModel subset_model(2, nan_region);
  SubsetOptions so;
  so.samples_per_level = 1000;
  const auto s = subset_simulation(subset_model, so);
  INFO("subset " << s.probability << " (CoV " << s.cov << "), exact " << p);
  CHECK(s.probability > p / 3.0);
  CHECK(s.probability < p * 3.0);
  AnalyticModel worst_model(2, nan_region);
  WorstCaseOptions wo;
  wo.half_width = 3.0;
  CHECK(worst_case(worst_model, wo).g == -1.0);
  CHECK(limit_state_or_failure(std::nan("")) == -1.0);
  CHECK(limit_state_or_failure(0.25) == 0.25);
}
