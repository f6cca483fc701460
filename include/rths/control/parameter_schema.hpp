// What parameters a controller type takes: each declared once with its name (the study key and
// `--param NAME`), kind, default, bounds, unit and a one-line description, as Ceres documents
// each Options field. The study reader, `rths simulate --param`, `rths controllers`, the docs
// table in docs/study-format.md (checked by a test) and tools that search over parameters all
// read the same declaration.
//
//     struct Options { double kp = 2.0; ... };                    // defaults live here, once
//     static const OptionsSchema<Options> s = OptionsSchema<Options>("pi-p")
//         .number("kp", &Options::kp, {}, "1", "proportional gain");
//     Options o = s.read(given);   // checks names, kinds and bounds; absent ones keep defaults
#pragma once

#include <functional>
#include <string_view>
#include <type_traits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rths/control/controller_parameters.hpp"

namespace rths {

enum class ParameterKind {
  kNumber,   ///< a finite double (integers are accepted)
  kInteger,  ///< a whole number
  kFlag,     ///< true or false
  kString,   ///< text, optionally one of a list of choices
  kPath,     ///< a file, resolved against the study file's folder; its content is part of the study's identity
  kBlocks,   ///< a block diagram: the entry's [[controllers.LABEL.NAME]] tables (block_diagram.hpp); its
             ///< files are part of the study's identity
};

std::string_view to_string(ParameterKind k);

/// One declared parameter.
struct ParameterInfo {
  std::string name;         ///< study key and --param NAME: lowercase, digits, '_'
  ParameterKind kind = ParameterKind::kNumber;
  ControllerParameters::Value default_value;  ///< the value when not given
  ParameterBounds bounds;                     ///< numbers and integers
  std::vector<std::string> choices;           ///< strings: the allowed values (empty: any)
  std::string unit;         ///< e.g. "1/s", "m"; "1" for dimensionless; empty for flags and text
  std::string description;  ///< one line

  /// The default as a study file would spell it ("2", "true", "\"tustin\"").
  std::string default_text() const;
  /// "> 0", "[0, 1]", "one of a, b", or empty when anything of the kind goes.
  std::string range_text() const;
};

/// The declared parameters of one controller type (type-erased: names, kinds and documentation).
class ParameterSchema {
 public:
  ParameterSchema() = default;
  explicit ParameterSchema(std::string type) : type_(std::move(type)) {}

  const std::string& type() const { return type_; }
  const std::vector<ParameterInfo>& parameters() const { return parameters_; }
  const ParameterInfo* find(const std::string& name) const;
  void add(ParameterInfo info);

  /// Throws InputError for a given name that the schema does not declare, naming where it was
  /// given, the controller and the names it knows.
  void check_known(const ControllerParameters& given) const;

  /// A Markdown table: parameter, kind, default, range, unit, meaning.
  std::string markdown() const;
  /// Plain text, one parameter a line, for --help and `rths controllers`.
  std::string text() const;

 private:
  std::string type_;
  std::vector<ParameterInfo> parameters_;
};

/// The range check of OptionsSchema::IsValid: finite and within `info.bounds`; else false with
/// "TYPE parameter 'NAME' = VALUE UNIT, expected RANGE" in `why`.
bool check_number_parameter(const std::string& type, const ParameterInfo& info, double value, std::string* why);

/// A ParameterSchema bound to the fields of an Options struct: reads given parameters into
/// Options (absent ones keep the struct's in-class defaults) and validates Options built in
/// code with the same bounds, so that messages name the study key either way.
template <class Options>
class OptionsSchema {
 public:
  explicit OptionsSchema(std::string type) : schema_(std::move(type)) {}

  template <class Field>
  OptionsSchema& number(std::string name, Field field, ParameterBounds bounds, std::string unit,
                        std::string description) {
    auto get = accessor<double>(field);
    ParameterInfo info{std::move(name), ParameterKind::kNumber, get(defaults_), bounds, {}, std::move(unit),
                       std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) {
      get(o) = p.number(info.name, get(o), info.bounds);
    });
    checkers_.push_back([get, info, type = schema_.type()](Options& o, std::string* why) {
      return check_number_parameter(type, info, get(o), why);
    });
    schema_.add(std::move(info));
    return *this;
  }

  template <class Field>
  OptionsSchema& flag(std::string name, Field field, std::string description) {
    auto get = accessor<bool>(field);
    ParameterInfo info{std::move(name), ParameterKind::kFlag, get(defaults_), {}, {}, {}, std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) { get(o) = p.flag(info.name, get(o)); });
    schema_.add(std::move(info));
    return *this;
  }

  template <class Field>
  OptionsSchema& text(std::string name, Field field, std::vector<std::string> choices, std::string description) {
    auto get = accessor<std::string>(field);
    ParameterInfo info{std::move(name), ParameterKind::kString, get(defaults_), {}, std::move(choices), {},
                       std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) {
      get(o) = p.text(info.name, get(o), info.choices);
    });
    schema_.add(std::move(info));
    return *this;
  }

  template <class Field>
  OptionsSchema& integer(std::string name, Field field, ParameterBounds bounds, std::string unit,
                         std::string description) {
    auto get = accessor<long long>(field);
    ParameterInfo info{std::move(name), ParameterKind::kInteger, get(defaults_), bounds, {}, std::move(unit),
                       std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) {
      get(o) = p.integer(info.name, get(o), info.bounds);
    });
    checkers_.push_back([get, info, type = schema_.type()](Options& o, std::string* why) {
      return check_number_parameter(type, info, static_cast<double>(get(o)), why);
    });
    schema_.add(std::move(info));
    return *this;
  }

  /// A file: the study reader resolves it against the study's folder and puts its content in the
  /// study's identity.
  template <class Field>
  OptionsSchema& path(std::string name, Field field, std::string description) {
    auto get = accessor<std::string>(field);
    ParameterInfo info{std::move(name), ParameterKind::kPath, get(defaults_), {}, {}, {}, std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) { get(o) = p.text(info.name, get(o)); });
    schema_.add(std::move(info));
    return *this;
  }

  /// A block diagram, given as [[controllers.LABEL.NAME]] tables (block_diagram.hpp); the field
  /// is a std::shared_ptr<const BlockDiagramSpec>, null when not given.
  template <class Field>
  OptionsSchema& diagram(std::string name, Field field, std::string description) {
    auto get = accessor<std::shared_ptr<const BlockDiagramSpec>>(field);
    ParameterInfo info{std::move(name), ParameterKind::kBlocks, get(defaults_), {}, {}, {}, std::move(description)};
    readers_.push_back([get, info](const ControllerParameters& p, Options& o) { get(o) = p.diagram(info.name, get(o)); });
    schema_.add(std::move(info));
    return *this;
  }

  const ParameterSchema& schema() const { return schema_; }

  /// Options from given parameters. Throws InputError (naming where each was given) for
  /// unknown names, wrong kinds and values out of range.
  Options read(const ControllerParameters& given) const {
    schema_.check_known(given);
    Options o = defaults_;
    for (const auto& r : readers_) r(given, o);
    return o;
  }

  /// False, with `why` naming the study key, its value and the range, when a field is out of range.
  bool IsValid(const Options& options, std::string* why) const {
    Options o = options;
    for (const auto& c : checkers_) {
      if (!c(o, why)) return false;
    }
    return true;
  }

 private:
  template <class T, class Field>
  static std::function<T&(Options&)> accessor(Field field) {
    if constexpr (std::is_member_object_pointer_v<Field>) {
      return [field](Options& o) -> T& { return o.*field; };
    } else {
      return field;
    }
  }
  ParameterSchema schema_;
  Options defaults_{};
  std::vector<std::function<void(const ControllerParameters&, Options&)>> readers_;
  std::vector<std::function<bool(Options&, std::string*)>> checkers_;
};

}  // namespace rths
