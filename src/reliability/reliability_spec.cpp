#include "reliability/reliability_spec_reader.hpp"

#include <boost/math/distributions/normal.hpp>
#include <charconv>
#include <cmath>
#include <string>

namespace rths {
namespace {

/// [reliability]'s box: "K-sigma" or [q, 1 − q].
void read_reliability_box(const TomlReader& r, const toml::value& x, ReliabilitySpec& t) {
  const std::string key = "reliability.box";
  if (x.is_string()) {
    const std::string text = x.as_string().str;
    double k = 0.0;
    const auto dash = text.find("-sigma");
    const auto [end, ec] = std::from_chars(text.data(), text.data() + (dash == std::string::npos ? 0 : dash), k);
    if (dash == std::string::npos || dash + 6 != text.size() || ec != std::errc() || end != text.data() + dash ||
        !(k > 0.0 && k <= 8.0)) {
      r.fail(x, key, "got '" + text + "', expected \"K-sigma\" (K in (0, 8], e.g. \"3-sigma\") or [q, 1 - q]");
    }
    t.box_half_width = k;
    t.box_text = text;
    return;
  }
  if (!x.is_array() || x.as_array().size() != 2) r.fail(x, key, "expected \"3-sigma\" or a pair of quantiles [q, 1 - q]");
  const double q = r.number(x.as_array()[0], key), q1 = r.number(x.as_array()[1], key);
  if (!(q > 0.0 && q < 0.5) || std::fabs(q + q1 - 1.0) > 1e-12) {
    r.fail(x, key, fmt::format("[{}, {}]: expected [q, 1 - q] with q in (0, 0.5)", q, q1));
  }
  t.box_half_width = -boost::math::quantile(boost::math::normal(), q);
  t.box_text = fmt::format("[{}, {}]", q, q1);
}

}  // namespace

std::optional<ReliabilitySpec> read_reliability_table(const TomlReader& r, const toml::value& root,
                                                      bool plant_varies) {
  const toml::value* v = r.find(root, "reliability");
  if (!v) return std::nullopt;
  r.table(*v, "reliability");
  r.check_keys(*v, {"failure", "method", "samples_per_level", "conditional_probability", "max_levels", "samples",
                    "budget", "box", "seed", "replicates"},
               "reliability");
  ReliabilitySpec t;
  t.where = fmt::format("{}:{}", r.source(), v->location().line());
  const toml::value* f = r.find(*v, "failure");
  if (!f) r.fail(*v, "reliability", "missing key 'failure', e.g. [\"not-ok\", \"J4 > 20\", \"force_margin < 0.1\"]");
  if (!f->is_array() || f->as_array().empty()) r.fail(*f, "reliability.failure", "expected a non-empty array of events");
  for (const auto& e : f->as_array()) {
    std::string why;
    const auto event = parse_failure_event(r.string(e, "reliability.failure"), &why);
    if (!event) r.fail(e, "reliability.failure", "'" + e.as_string().str + "': " + why);
    t.failure.push_back(*event);
  }
  if (const toml::value* x = r.find(*v, "method")) {
    const std::string m = r.string(*x, "reliability.method");
    if (m == "monte-carlo") t.method = ReliabilitySpec::Method::kMonteCarlo;
    else if (m == "subset") t.method = ReliabilitySpec::Method::kSubset;
    else if (m == "form") t.method = ReliabilitySpec::Method::kForm;
    else if (m == "worst-case") t.method = ReliabilitySpec::Method::kWorstCase;
    else r.fail(*x, "reliability.method", "got '" + m + "', expected monte-carlo, subset, form or worst-case");
  }
  if (const toml::value* x = r.find(*v, "samples_per_level")) {
    t.samples_per_level = r.count(*x, "reliability.samples_per_level");
    if (t.samples_per_level < 10 || t.samples_per_level > 10'000'000) r.fail(*x, "reliability.samples_per_level", fmt::format("got {}, expected 10..10000000", t.samples_per_level));
  }
  if (const toml::value* x = r.find(*v, "conditional_probability")) {
    t.conditional_probability = r.number(*x, "reliability.conditional_probability");
    if (!(t.conditional_probability > 0.0 && t.conditional_probability <= 0.5)) {
      r.fail(*x, "reliability.conditional_probability", fmt::format("got {}, expected a value in (0, 0.5]", t.conditional_probability));
    }
  }
  const double seeds = static_cast<double>(t.samples_per_level) * t.conditional_probability;
  const double length = 1.0 / t.conditional_probability;
  if (std::fabs(seeds - std::round(seeds)) > 1e-9 || std::fabs(length - std::round(length)) > 1e-9) {
    r.fail(*v, "reliability", fmt::format("samples_per_level = {} and conditional_probability = {}: N·p0 and 1/p0 "
                                          "must be whole numbers (e.g. 1000 and 0.1)",
                                          t.samples_per_level, t.conditional_probability));
  }
  if (const toml::value* x = r.find(*v, "max_levels")) {
    const auto levels = r.count(*x, "reliability.max_levels");
    if (levels < 1 || levels > 100) r.fail(*x, "reliability.max_levels", fmt::format("got {}, expected 1..100", levels));
    t.max_levels = static_cast<std::uint32_t>(levels);
  }
  if (const toml::value* x = r.find(*v, "samples")) {
    t.samples = r.count(*x, "reliability.samples");
    if (t.samples < 1 || t.samples > 100'000'000) r.fail(*x, "reliability.samples", fmt::format("got {}, expected 1..100000000", t.samples));
  }
  if (const toml::value* x = r.find(*v, "budget")) {
    const auto budget = r.count(*x, "reliability.budget");
    if (budget < 20 || budget > 1'000'000) r.fail(*x, "reliability.budget", fmt::format("got {}, expected 20..1000000", budget));
    t.budget = static_cast<std::uint32_t>(budget);
  }
  if (const toml::value* x = r.find(*v, "box")) read_reliability_box(r, *x, t);
  if (const toml::value* x = r.find(*v, "seed")) t.seed = r.count(*x, "reliability.seed");
  if (const toml::value* x = r.find(*v, "replicates")) {
    const auto k = r.count(*x, "reliability.replicates");
    if (k < 1 || k > 100) r.fail(*x, "reliability.replicates", fmt::format("got {}, expected 1..100", k));
    if (k > 1 && t.method != ReliabilitySpec::Method::kSubset) {
      r.fail(*x, "reliability.replicates", "replicates are for method = \"subset\" (Monte Carlo states its exact interval)");
    }
    t.replicates = static_cast<std::uint32_t>(k);
  }
  if (!plant_varies) {
    r.fail(*v, "reliability", "the study's plant has no parameter with a distribution: nothing to be uncertain about");
  }
  return t;
}


std::string_view ReliabilitySpec::method_name(Method m) {
  switch (m) {
    case Method::kMonteCarlo: return "monte-carlo";
    case Method::kSubset: return "subset";
    case Method::kForm: return "form";
    case Method::kWorstCase: return "worst-case";
  }
  return "subset";
}

}  // namespace rths
