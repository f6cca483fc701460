// The parameters a study (or the command line) gives a controller: typed, validated reads, and
// a record of which were read, so that a misspelt parameter is an error, not a silent default.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace rths {

struct BlockDiagramSpec;  // block_diagram.hpp

/// Allowed range of a numeric parameter.
struct ParameterBounds {
  std::optional<double> min;   ///< lower bound
  std::optional<double> max;   ///< upper bound
  bool min_exclusive = false;  ///< value must be > min (not ≥)
  bool max_exclusive = false;  ///< value must be < max (not ≤)

  static ParameterBounds positive() { return {0.0, std::nullopt, true, false}; }
  static ParameterBounds non_negative() { return {0.0, std::nullopt, false, false}; }
  static ParameterBounds between(double lo, double hi) { return {lo, hi, false, false}; }
};

/// Name → value (number, integer, bool, string, or a block diagram's tables), each remembering where it was given
/// (e.g. "studies/mine.toml:12") for messages.
///
/// A controller reads its parameters in its factory:
///
///     const double kp = params.number("kp", 2.0);                       // default 2
///     const double tau = params.number("tau_s", 1e-3, rths::ParameterBounds::positive());
///     const bool on = params.flag("boundary_layer", true);
///
/// Every read is checked; errors (InputError) name the controller, the parameter, where it was
/// given and what was expected. After the factory returns, any parameter it did not read is
/// reported as unknown.
class ControllerParameters {
 public:
  using Value = std::variant<double, long long, bool, std::string, std::shared_ptr<const BlockDiagramSpec>>;

  using Bounds = ParameterBounds;

  ControllerParameters() = default;
  /// `owner` names the controller in messages, e.g. "controller 'SMC' (smc)".
  explicit ControllerParameters(std::string owner) : owner_(std::move(owner)) {}

  void set(const std::string& name, Value value, std::string where = {});
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::string& owner() const { return owner_; }

  /// A number (integers are accepted), finite and within bounds; `fallback` when absent.
  double number(const std::string& name, double fallback, const Bounds& bounds = {}) const;
  /// An integer within bounds; `fallback` when absent.
  long long integer(const std::string& name, long long fallback, const Bounds& bounds = {}) const;
  bool flag(const std::string& name, bool fallback) const;
  /// A string; when `choices` is not empty, one of them.
  std::string text(const std::string& name, const std::string& fallback,
                   const std::vector<std::string>& choices = {}) const;
  /// A block diagram's tables (a blocks controller's `block`); `fallback` when absent.
  std::shared_ptr<const BlockDiagramSpec> diagram(const std::string& name,
                                                  std::shared_ptr<const BlockDiagramSpec> fallback) const;

  /// Names given but never read.
  std::vector<std::string> unread() const;
  /// Throws InputError listing the unread names (call after the controller was built).
  void require_all_read() const;
  std::vector<std::string> names() const;
  /// The value given for `name` (not marked as read), or nullptr.
  const Value* value(const std::string& name) const;
  /// Where `name` was given ("FILE:LINE", "--param"), or empty.
  std::string where(const std::string& name) const;

 private:
  struct Entry {
    Value value;
    std::string where;
  };
  const Entry* find(const std::string& name) const;
  [[noreturn]] void fail(const std::string& name, const std::string& what) const;

  std::string owner_ = "controller";
  std::map<std::string, Entry> values_;
  mutable std::set<std::string> read_;
};

}  // namespace rths
