#include "rths/control/controller_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "rths/error.hpp"

namespace rths {

const ControllerParameters::Value* ControllerParameters::value(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second.value;
}

void ControllerParameters::set(const std::string& name, Value value, std::string where) {
  values_[name] = Entry{std::move(value), std::move(where)};
}

const ControllerParameters::Entry* ControllerParameters::find(const std::string& name) const {
  read_.insert(name);
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

void ControllerParameters::fail(const std::string& name, const std::string& what) const {
  const auto it = values_.find(name);
  const std::string where = it != values_.end() && !it->second.where.empty() ? it->second.where + ": " : "";
  throw InputError(fmt::format("{}{} parameter '{}': {}", where, owner_, name, what));
}

double ControllerParameters::number(const std::string& name, double fallback, const Bounds& b) const {
  const Entry* e = find(name);
  if (!e) return fallback;
  double v = 0.0;
  if (const auto* d = std::get_if<double>(&e->value)) v = *d;
  else if (const auto* i = std::get_if<long long>(&e->value)) v = static_cast<double>(*i);
  else fail(name, "expected a number");
  if (!std::isfinite(v)) fail(name, "expected a finite number");
  if (b.min && (b.min_exclusive ? !(v > *b.min) : !(v >= *b.min))) {
    fail(name, fmt::format("{} is out of range, expected {} {}", v, b.min_exclusive ? ">" : ">=", *b.min));
  }
  if (b.max && (b.max_exclusive ? !(v < *b.max) : !(v <= *b.max))) {
    fail(name, fmt::format("{} is out of range, expected {} {}", v, b.max_exclusive ? "<" : "<=", *b.max));
  }
  return v;
}

long long ControllerParameters::integer(const std::string& name, long long fallback, const Bounds& b) const {
  const Entry* e = find(name);
  if (!e) return fallback;
  const auto* i = std::get_if<long long>(&e->value);
  if (!i) fail(name, "expected an integer");
  const auto v = static_cast<double>(*i);
  if (b.min && (b.min_exclusive ? !(v > *b.min) : !(v >= *b.min))) fail(name, fmt::format("{} is out of range", *i));
  if (b.max && (b.max_exclusive ? !(v < *b.max) : !(v <= *b.max))) fail(name, fmt::format("{} is out of range", *i));
  return *i;
}

bool ControllerParameters::flag(const std::string& name, bool fallback) const {
  const Entry* e = find(name);
  if (!e) return fallback;
  const auto* v = std::get_if<bool>(&e->value);
  if (!v) fail(name, "expected true or false");
  return *v;
}

std::string ControllerParameters::text(const std::string& name, const std::string& fallback,
                                       const std::vector<std::string>& choices) const {
  const Entry* e = find(name);
  if (!e) return fallback;
  const auto* v = std::get_if<std::string>(&e->value);
  if (!v) fail(name, "expected a string");
  if (!choices.empty() && std::find(choices.begin(), choices.end(), *v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(name, "'" + *v + "' is not one of " + list);
  }
  return *v;
}

std::shared_ptr<const BlockDiagramSpec> ControllerParameters::diagram(
    const std::string& name, std::shared_ptr<const BlockDiagramSpec> fallback) const {
  const Entry* e = find(name);
  if (!e) return fallback;
  const auto* v = std::get_if<std::shared_ptr<const BlockDiagramSpec>>(&e->value);
  if (!v || !*v) fail(name, "expected [[...." + name + "]] tables (a block diagram)");
  return *v;
}

std::vector<std::string> ControllerParameters::unread() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : values_) {
    if (!read_.count(name)) out.push_back(name);
  }
  return out;
}

std::vector<std::string> ControllerParameters::names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : values_) out.push_back(name);
  return out;
}

std::string ControllerParameters::where(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::string() : it->second.where;
}

void ControllerParameters::require_all_read() const {
  const auto names = unread();
  if (names.empty()) return;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
  const std::string where = values_.at(names.front()).where;
  throw InputError(fmt::format("{}{}: unknown parameter{} {}", where.empty() ? "" : where + ": ", owner_,
                               names.size() > 1 ? "s" : "", list));
}

}  // namespace rths
