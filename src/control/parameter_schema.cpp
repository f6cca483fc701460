#include "rths/control/parameter_schema.hpp"

#include <cmath>
#include <fmt/core.h>

#include "rths/error.hpp"

namespace rths {

std::string_view to_string(ParameterKind k) {
  switch (k) {
    case ParameterKind::kNumber: return "number";
    case ParameterKind::kInteger: return "integer";
    case ParameterKind::kFlag: return "flag";
    case ParameterKind::kString: return "string";
    case ParameterKind::kPath: return "path";
    case ParameterKind::kBlocks: return "block tables";
  }
  return "number";
}

std::string ParameterInfo::default_text() const {
  struct Visitor {
    std::string operator()(double v) const { return fmt::format("{}", v); }
    std::string operator()(long long v) const { return fmt::format("{}", v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return "\"" + v + "\""; }
    std::string operator()(const std::shared_ptr<const BlockDiagramSpec>& v) const { return v ? "(given)" : "required"; }
  };
  return std::visit(Visitor{}, default_value);
}

std::string ParameterInfo::range_text() const {
  if (!choices.empty()) {
    std::string out = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
    return out;
  }
  const auto& b = bounds;
  if (b.min && b.max) {
    return fmt::format("{}{}, {}{}", b.min_exclusive ? "(" : "[", *b.min, *b.max, b.max_exclusive ? ")" : "]");
  }
  if (b.min) return fmt::format("{} {}", b.min_exclusive ? ">" : ">=", *b.min);
  if (b.max) return fmt::format("{} {}", b.max_exclusive ? "<" : "<=", *b.max);
  return "";
}

const ParameterInfo* ParameterSchema::find(const std::string& name) const {
  for (const auto& p : parameters_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

void ParameterSchema::add(ParameterInfo info) {
  if (find(info.name)) throw std::logic_error("parameter '" + info.name + "' declared twice for " + type_);
  parameters_.push_back(std::move(info));
}

void ParameterSchema::check_known(const ControllerParameters& given) const {
  for (const auto& name : given.names()) {
    if (find(name)) continue;
    std::string known;
    for (const auto& p : parameters_) known += (known.empty() ? "" : ", ") + p.name;
    const std::string where = given.where(name);
    throw InputError(fmt::format("{}{}: unknown parameter '{}'; {} takes {}", where.empty() ? "" : where + ": ",
                                 given.owner(), name, type_, known.empty() ? "no parameters" : known));
  }
}

std::string ParameterSchema::markdown() const {
  std::string out = "| parameter | kind | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& p : parameters_) {
    const std::string range = p.range_text();
    out += fmt::format("| `{}` | {} | `{}` | {} | {} | {} |\n", p.name, to_string(p.kind), p.default_text(),
                       range.empty() ? "any" : range, p.unit.empty() ? "–" : p.unit, p.description);
  }
  return out;
}

std::string ParameterSchema::text() const {
  std::string out;
  for (const auto& p : parameters_) {
    const std::string range = p.range_text();
    out += fmt::format("  {:<22} {:<12} default {}{}{}\n  {:<22} {}\n", p.name, to_string(p.kind), p.default_text(),
                       p.unit.empty() || p.unit == "1" ? "" : " " + p.unit, range.empty() ? "" : ", " + range, "",
                       p.description);
  }
  return out;
}

bool check_number_parameter(const std::string& type, const ParameterInfo& info, double v, std::string* why) {
  auto fail = [&](const std::string& what) {
    if (why) *why = fmt::format("{} parameter '{}' {}", type, info.name, what);
    return false;
  };
  if (!std::isfinite(v)) return fail("is not finite");
  const auto& b = info.bounds;
  const bool low = b.min && (b.min_exclusive ? !(v > *b.min) : !(v >= *b.min));
  const bool high = b.max && (b.max_exclusive ? !(v < *b.max) : !(v <= *b.max));
  if (low || high) {
    return fail(fmt::format("= {}{}, expected {}", v, info.unit.empty() || info.unit == "1" ? "" : " " + info.unit,
                            info.range_text()));
  }
  return true;
}

}  // namespace rths
