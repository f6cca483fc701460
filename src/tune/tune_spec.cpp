#include "tune/tune_spec_reader.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rths/control/controller_registry.hpp"

namespace rths {
namespace {

/// "crs2+bobyqa", "direct-l", "bobyqa": the NLopt stages of a tuning.
void read_tune_algorithm(const TomlReader& r, const toml::value& v, TuneSpec& t) {
  static const std::set<std::string> global = {"crs2", "direct-l", "isres"};
  static const std::set<std::string> local = {"bobyqa", "cobyla", "neldermead"};
  const std::string text = r.string(v, "tune.algorithm");
  const auto plus = text.find('+');
  const std::string first = text.substr(0, plus);
  const std::string second = plus == std::string::npos ? "" : text.substr(plus + 1);
  const std::string expected =
      "expected GLOBAL+LOCAL, GLOBAL or LOCAL with GLOBAL one of crs2, direct-l, isres and LOCAL one of bobyqa, "
      "cobyla, neldermead (e.g. \"crs2+bobyqa\")";
  t.global_algorithm.clear();
  t.local_algorithm.clear();
  if (plus == std::string::npos) {
    if (global.count(first)) t.global_algorithm = first;
    else if (local.count(first)) t.local_algorithm = first;
    else r.fail(v, "tune.algorithm", "got '" + text + "', " + expected);
    return;
  }
  if (!global.count(first) || !local.count(second)) r.fail(v, "tune.algorithm", "got '" + text + "', " + expected);
  t.global_algorithm = first;
  t.local_algorithm = second;
}

/// [tune.parameters.NAME]: a number parameter of the tuned controller, within its range.
TuneParameter read_tune_parameter(const TomlReader& r, const std::string& name, const toml::value& v,
                                  const ControllerEntry& entry) {
  const std::string where = "tune.parameters." + name;
  r.table(v, where);
  r.check_keys(v, {"lower", "upper", "log"}, where);
  TuneParameter p;
  p.name = name;
  p.where = fmt::format("{}:{}", r.source(), v.location().line());
  const toml::value* lower = r.find(v, "lower");
  const toml::value* upper = r.find(v, "upper");
  if (!lower || !upper) r.fail(v, where, "needs 'lower' and 'upper'");
  p.lower = r.number(*lower, where + ".lower");
  p.upper = r.number(*upper, where + ".upper");
  if (const toml::value* l = r.find(v, "log")) p.log = r.boolean(*l, where + ".log");
  if (!(p.lower < p.upper)) r.fail(*lower, where + ".lower", fmt::format("lower = {} must be < upper = {}", p.lower, p.upper));
  if (p.log && !(p.lower > 0.0)) r.fail(*lower, where + ".lower", "log = true needs lower > 0");
  if (!entry.spec.plugin.empty()) return p;  // a plug-in checks its own parameters when built
  const ControllerType* type = find_controller_type(entry.spec.type);
  const ParameterInfo* info = type ? type->parameters.find(name) : nullptr;
  if (!info) {
    std::string known, diagram;
    for (const auto& q : type->parameters.parameters()) {
      known += (known.empty() ? "" : ", ") + q.name;
      if (q.kind == ParameterKind::kBlocks) diagram = q.name;
    }
    r.fail(v, where, fmt::format("controller '{}' ({}) has no parameter '{}'; it takes {}{}", entry.label,
                                 entry.spec.type, name, known,
                                 diagram.empty() ? "" : "; the numbers of its [[..." + diagram + "]] tables cannot be "
                                                        "searched by rths tune yet (tune a built-in type or a plug-in)"));
  }
  if (info->kind != ParameterKind::kNumber) {
    r.fail(v, where, fmt::format("'{}' is a {} parameter; rths tune searches number parameters only (for now)", name,
                                 to_string(info->kind)));
  }
  std::string why;
  if (!check_number_parameter(entry.spec.type, *info, p.lower, &why)) r.fail(*lower, where + ".lower", why);
  if (!check_number_parameter(entry.spec.type, *info, p.upper, &why)) r.fail(*upper, where + ".upper", why);
  return p;
}

/// [tune] constraints: an array of "STATISTIC(QUANTITY) >= BOUND" (or <=), possibly empty.
void read_tune_constraints(const TomlReader& r, const toml::value& x, TuneSpec& t) {
  if (!x.is_array()) r.fail(x, "tune.constraints", "expected an array of strings, e.g. [\"min(force_margin) >= 0.2\"]");
  for (const auto& c : x.as_array()) {
    const std::string text = r.string(c, "tune.constraints");
    std::string why;
    const auto constraint = parse_tune_constraint(text, &why);
    if (!constraint) r.fail(c, "tune.constraints", "'" + text + "': " + why);
    t.constraints.push_back(*constraint);
  }
}

/// [tune]: which controller, objective, budget, seed, validation, algorithm, parameters.
}  // namespace

std::optional<TuneSpec> read_tune_table(const TomlReader& r, const toml::value& root,
                                        const std::vector<ControllerEntry>& controllers) {
  const toml::value* v = r.find(root, "tune");
  if (!v) return std::nullopt;
  r.table(*v, "tune");
  r.check_keys(*v, {"controller", "objective", "budget", "seed", "validation_samples", "algorithm", "global_share",
                    "parameters", "constraints", "validation_reliability"},
               "tune");
  TuneSpec t;
  t.where = fmt::format("{}:{}", r.source(), v->location().line());
  const toml::value* c = r.find(*v, "controller");
  if (!c) r.fail(*v, "tune", "missing key 'controller' (the label of a [controllers.*] entry)");
  t.controller = r.string(*c, "tune.controller");
  const auto it = std::find_if(controllers.begin(), controllers.end(),
                               [&](const ControllerEntry& e) { return e.label == t.controller; });
  if (it == controllers.end()) {
    std::string labels;
    for (const auto& e : controllers) labels += (labels.empty() ? "" : ", ") + e.label;
    r.fail(*c, "tune.controller", "no [controllers." + t.controller + "] in this study; its controllers are " + labels);
  }
  t.controller_index = static_cast<std::size_t>(it - controllers.begin());
  const toml::value* o = r.find(*v, "objective");
  if (!o) r.fail(*v, "tune", "missing key 'objective', e.g. \"p95(J4)\"");
  try {
    t.objective = Objective::parse(r.string(*o, "tune.objective"));
  } catch (const InputError& e) {
    r.fail(*o, "tune.objective", e.what());
  }
  const toml::value* b = r.find(*v, "budget");
  if (!b) r.fail(*v, "tune", "missing key 'budget' (evaluations of the objective)");
  t.budget = r.count(*b, "tune.budget");
  if (t.budget < 1 || t.budget > 100000) r.fail(*b, "tune.budget", fmt::format("got {}, expected 1..100000", t.budget));
  if (const toml::value* x = r.find(*v, "seed")) t.seed = r.count(*x, "tune.seed");
  if (const toml::value* x = r.find(*v, "validation_samples")) {
    t.validation_samples = r.count(*x, "tune.validation_samples");
    if (t.validation_samples < 1 || t.validation_samples > 1'000'000) {
      r.fail(*x, "tune.validation_samples", "expected 1..1000000");
    }
  }
  if (const toml::value* x = r.find(*v, "algorithm")) read_tune_algorithm(r, *x, t);
  if (const toml::value* x = r.find(*v, "global_share")) {
    t.global_share = r.number(*x, "tune.global_share");
    if (!(t.global_share > 0.0 && t.global_share < 1.0)) r.fail(*x, "tune.global_share", "expected a share in (0, 1)");
  }
  if (const toml::value* x = r.find(*v, "constraints")) read_tune_constraints(r, *x, t);
  if (const toml::value* x = r.find(*v, "validation_reliability")) {
    t.validation_reliability = r.boolean(*x, "tune.validation_reliability");
  }
  const toml::value* ps = r.find(*v, "parameters");
  if (!ps || !ps->is_table() || ps->as_table().empty()) {
    r.fail(ps ? *ps : *v, "tune.parameters", "at least one [tune.parameters.NAME] table with lower and upper");
  }
  std::vector<std::pair<std::size_t, TuneParameter>> ordered;
  for (const auto& [name, p] : ps->as_table()) {
    ordered.emplace_back(p.location().line(), read_tune_parameter(r, name, p, *it));
  }
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, p] : ordered) t.parameters.push_back(std::move(p));
  return t;
}


std::string TuneSpec::algorithm() const {
  if (global_algorithm.empty()) return local_algorithm;
  if (local_algorithm.empty()) return global_algorithm;
  return global_algorithm + "+" + local_algorithm;
}

}  // namespace rths
