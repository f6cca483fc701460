// The study reader's view of a TOML tree: lookups and typed values whose errors name the file,
// the line and the key ("SOURCE:LINE: key 'K': ..."). Shared by the study's own tables and those
// that other rooms own ([tune] in tune/, [reliability] in reliability/).
#pragma once

#include <cmath>
#include <cstdint>
#include <fmt/core.h>
#include <set>
#include <string>
#include <toml.hpp>

#include "rths/error.hpp"

namespace rths {

/// Reads one study's TOML tree, producing messages "SOURCE:LINE: key 'K': ...".
class TomlReader {
 public:
  explicit TomlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::value& v, const std::string& key, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: key '{}': {}", source_, v.location().line(), key, what));
  }
  [[noreturn]] void fail_at(std::size_t line, const std::string& key, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: key '{}': {}", source_, line, key, what));
  }

  void check_keys(const toml::value& table, const std::set<std::string>& allowed, const std::string& where) const {
    for (const auto& [k, v] : table.as_table()) {
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(v, where.empty() ? k : where + "." + k, "unknown key; expected one of: " + list);
      }
    }
  }

  const toml::value* find(const toml::value& table, const std::string& key) const {
    const auto& t = table.as_table();
    const auto it = t.find(key);
    return it == t.end() ? nullptr : &it->second;
  }

  double number(const toml::value& v, const std::string& key) const {
    double x = 0.0;
    if (v.is_integer()) x = static_cast<double>(v.as_integer());
    else if (v.is_floating()) x = v.as_floating();
    else fail(v, key, "expected a number");
    if (!std::isfinite(x)) fail(v, key, "expected a finite number");
    return x;
  }
  std::uint64_t count(const toml::value& v, const std::string& key) const {
    if (!v.is_integer() || v.as_integer() < 0) fail(v, key, "expected a non-negative integer");
    return static_cast<std::uint64_t>(v.as_integer());
  }
  bool boolean(const toml::value& v, const std::string& key) const {
    if (!v.is_boolean()) fail(v, key, "expected true or false");
    return v.as_boolean();
  }
  std::string string(const toml::value& v, const std::string& key) const {
    if (!v.is_string()) fail(v, key, "expected a string");
    return v.as_string().str;
  }
  const toml::value& table(const toml::value& v, const std::string& key) const {
    if (!v.is_table()) fail(v, key, "expected a table");
    return v;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace rths
