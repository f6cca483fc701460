#include "rths/study/study.hpp"

#include "rths/plant/plant_parameter_schema.hpp"
#include "control/python_support.hpp"
#include "reliability/reliability_spec_reader.hpp"
#include "study/toml_reader.hpp"
#include "tune/tune_spec_reader.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "rths/control/blocks_controller.hpp"
#include "rths/control/controller_registry.hpp"
#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/io/mat_matrices.hpp"
#include "rths/io/results_file.hpp"
#include "rths/model/ground_motion.hpp"

namespace rths {
namespace {


bool valid_label(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '+';
  });
}

/// The benchmark's uncertain parameters with its distributions (rths/plant/plant_parameter_schema.hpp).
std::vector<ParameterSpec> default_parameters() {
  std::vector<ParameterSpec> out;
  for (const auto& p : plant_parameter_schema()) {
    if (p.in_benchmark()) out.push_back({p.name, p.unit, Distribution::normal(p.nominal, p.benchmark_std)});
  }
  return out;
}

Distribution read_distribution(const TomlReader& r, const toml::value& t, const std::string& where) {
  const toml::value* kind_v = r.find(t, "distribution");
  if (!kind_v) r.fail(t, where, "missing key 'distribution' (fixed, normal, uniform, truncated-normal, lognormal)");
  const std::string kind = r.string(*kind_v, where + ".distribution");
  Distribution d;
  std::set<std::string> keys;
  if (kind == "fixed") {
    d.kind = Distribution::Kind::kFixed;
    keys = {"value"};
  } else if (kind == "normal") {
    d.kind = Distribution::Kind::kNormal;
    keys = {"mean", "std"};
  } else if (kind == "uniform") {
    d.kind = Distribution::Kind::kUniform;
    keys = {"lower", "upper"};
  } else if (kind == "truncated-normal") {
    d.kind = Distribution::Kind::kTruncatedNormal;
    keys = {"mean", "std", "lower", "upper"};
  } else if (kind == "lognormal") {
    d.kind = Distribution::Kind::kLognormal;
    keys = {"mu", "sigma"};
  } else {
    r.fail(*kind_v, where + ".distribution",
           "unknown distribution '" + kind + "'; expected fixed, normal, uniform, truncated-normal or lognormal");
  }
  std::set<std::string> allowed = keys;
  allowed.insert("distribution");
  r.check_keys(t, allowed, where);
  for (const auto& k : keys) {
    const toml::value* v = r.find(t, k);
    if (!v) r.fail(t, where, "distribution '" + kind + "' needs key '" + k + "'");
    const double x = r.number(*v, where + "." + k);
    if (k == "value") d.value = x;
    if (k == "mean") d.mean = x;
    if (k == "std") d.std = x;
    if (k == "lower") d.lower = x;
    if (k == "upper") d.upper = x;
    if (k == "mu") d.mu = x;
    if (k == "sigma") d.sigma = x;
  }
  std::string why;
  if (!d.IsValid(&why)) r.fail(t, where, why);
  return d;
}

std::string resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return (path.is_absolute() || base.empty() ? path : base / path).string();
}

/// Where a plug-in's path is looked for: as resolve(); a bare file name that is not beside the
/// study is also looked up among the plug-ins rths ships (build/plugins in the build tree,
/// <prefix>/lib/rths/plugins installed; the example feedforward plug-in is one).
std::vector<std::filesystem::path> plugin_candidates(const std::filesystem::path& base, const std::string& p) {
  std::vector<std::filesystem::path> out{resolve(base, p)};
  if (p.find('/') != std::string::npos) return out;
  const auto lib = library_directory();
  for (const auto& dir : {lib / "rths" / "plugins", lib / "plugins"}) out.push_back(dir / p);
  return out;
}

/// The first candidate that is a file; the study's line and every path looked for otherwise.
std::string resolve_plugin(const TomlReader& r, const toml::value& v, const std::string& key,
                           const std::filesystem::path& base, const std::string& p) {
  const auto candidates = plugin_candidates(base, p);
  std::error_code ec;
  for (const auto& c : candidates) {
    if (std::filesystem::is_regular_file(c, ec)) return c.string();
  }
  std::string looked;
  for (const auto& c : candidates) {
    looked += (looked.empty() ? "" : ", ") + std::filesystem::absolute(c, ec).string();
  }
  r.fail(v, key, "plug-in '" + p + "' not found: looked for " + looked);
}

/// A TOML array of numbers (`num = [1.0, 2.0]`), or one number as a 1-vector.
std::vector<double> read_numbers(const TomlReader& r, const toml::value& v, const std::string& key) {
  if (!v.is_array()) return {r.number(v, key)};
  std::vector<double> out;
  for (const auto& x : v.as_array()) out.push_back(r.number(x, key));
  return out;
}

/// A matrix inline: `a = [[1.0, 2.0], [0.0, 1.0]]` (rows), a row `[1.0, 2.0]`, or a number.
Eigen::MatrixXd read_matrix(const TomlReader& r, const toml::value& v, const std::string& key) {
  if (!v.is_array()) return Eigen::MatrixXd::Constant(1, 1, r.number(v, key));
  const auto& rows = v.as_array();
  if (rows.empty()) return Eigen::MatrixXd(0, 0);
  if (!rows.front().is_array()) {
    const auto row = read_numbers(r, v, key);
    return Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<long>(row.size()));
  }
  Eigen::MatrixXd m(static_cast<long>(rows.size()), static_cast<long>(rows.front().as_array().size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_array() || rows[i].as_array().size() != static_cast<std::size_t>(m.cols())) {
      r.fail(rows[i], key, fmt::format("row {} has another length than row 1 ({} numbers)", i + 1, m.cols()));
    }
    const auto row = read_numbers(r, rows[i], key);
    for (std::size_t j = 0; j < row.size(); ++j) m(static_cast<long>(i), static_cast<long>(j)) = row[j];
  }
  return m;
}

/// A state-space block's A, B, C, D: from a MATLAB file (with its optional ts) or inline.
void read_state_space(const TomlReader& r, const toml::value& bt, const std::string& at, const std::filesystem::path& base_dir,
                      BlockSpec& b) {
  const toml::value* file = r.find(bt, "file");
  const bool inline_abcd = r.find(bt, "a") || r.find(bt, "b") || r.find(bt, "c") || r.find(bt, "d");
  if (file && inline_abcd) r.fail(*file, at + ".file", "give either file or inline a, b, c, d, not both");
  if (file) {
    b.file = resolve(base_dir, r.string(*file, at + ".file"));
    try {
      auto m = read_mat_matrices(b.file, {"A", "B", "C", "D"}, {"ts"});
      b.a = m["A"];
      b.b = m["B"];
      b.c = m["C"];
      b.d = m["D"];
      if (m.count("ts") && !b.has_ts) {
        if (m["ts"].size() != 1) r.fail(*file, at + ".file", "variable ts must be a scalar (s)");
        b.ts_s = m["ts"](0, 0);
        b.has_ts = true;
      }
    } catch (const InputError& e) {
      r.fail(*file, at + ".file", e.what());
    }
  } else {
    for (const char* k : {"a", "b", "c", "d"}) {
      if (!r.find(bt, k)) r.fail(bt, at, std::string("missing key '") + k + "' (or file = \"....mat\" with A, B, C, D)");
    }
    b.a = read_matrix(r, *r.find(bt, "a"), at + ".a");
    b.b = read_matrix(r, *r.find(bt, "b"), at + ".b");
    b.c = read_matrix(r, *r.find(bt, "c"), at + ".c");
    b.d = read_matrix(r, *r.find(bt, "d"), at + ".d");
    // A column of B for one input may be written as a row: b = [1.0, 0.0] for 2 states.
    if (b.b.rows() == 1 && b.b.cols() == b.a.rows() && b.inputs.size() == 1 && b.a.rows() > 1) b.b.transposeInPlace();
  }
}

/// One [[...block]] table; `at` is its key ("controllers.B.block[2]").
BlockSpec read_block(const TomlReader& r, const toml::value& bt, const std::string& at, const std::filesystem::path& base_dir) {
  // The keys of each block type, beyond name, type, input and inputs.
  static const std::map<std::string, std::set<std::string>> keys = {
      {"gain", {"gain"}},
      {"sum", {}},
      {"saturation", {"lower", "upper"}},
      {"ad", {"range", "resolution"}},
      {"da", {"range", "resolution"}},
      {"transfer-function", {"num", "den", "domain", "discretize", "ts"}},
      {"state-space", {"a", "b", "c", "d", "file", "ts"}},
  };
  r.table(bt, at);
  BlockSpec b;
  b.where = fmt::format("{}:{}", r.source(), bt.location().line());
  const toml::value* name = r.find(bt, "name");
  const toml::value* type = r.find(bt, "type");
  if (!name) r.fail(bt, at, "missing key 'name' (its output signal is named after it)");
  if (!type) r.fail(bt, at, "missing key 'type' (gain, sum, saturation, ad, da, transfer-function, state-space)");
  b.name = r.string(*name, at + ".name");
  b.type = r.string(*type, at + ".type");
  const auto allowed = keys.find(b.type);
  if (allowed == keys.end()) {
    r.fail(*type, at + ".type", "unknown block type '" + b.type + "'; expected gain, sum, saturation, ad, da, "
                                "transfer-function or state-space");
  }
  std::set<std::string> ok = allowed->second;
  ok.insert({"name", "type", "input", "inputs"});
  r.check_keys(bt, ok, at);
  if (const toml::value* v = r.find(bt, "input")) b.inputs.push_back(r.string(*v, at + ".input"));
  if (const toml::value* v = r.find(bt, "inputs")) {
    if (!v->is_array()) r.fail(*v, at + ".inputs", "expected an array of signal names, e.g. [\"lead\", \"-x_m\"]");
    for (const auto& x : v->as_array()) b.inputs.push_back(r.string(x, at + ".inputs"));
  }
  auto number = [&](const char* key, double& out) {
    if (const toml::value* v = r.find(bt, key)) out = r.number(*v, at + "." + key);
  };
  number("gain", b.gain);
  number("lower", b.lower);
  number("upper", b.upper);
  number("range", b.converters.range);
  number("resolution", b.converters.resolution);
  if (const toml::value* v = r.find(bt, "ts")) {
    b.ts_s = r.number(*v, at + ".ts");
    b.has_ts = true;
  }
  if (const toml::value* v = r.find(bt, "domain")) b.domain = r.string(*v, at + ".domain");
  if (const toml::value* v = r.find(bt, "discretize")) b.discretize = r.string(*v, at + ".discretize");
  if (const toml::value* v = r.find(bt, "num")) b.num = read_numbers(r, *v, at + ".num");
  if (const toml::value* v = r.find(bt, "den")) b.den = read_numbers(r, *v, at + ".den");
  if (b.type == "transfer-function" && (b.num.empty() || b.den.empty())) r.fail(bt, at, "needs num and den");
  if (b.type == "state-space") read_state_space(r, bt, at, base_dir, b);
  return b;
}

/// A block-diagram parameter (ParameterKind::kBlocks): the [[KEY]] tables at `blocks`, e.g.
/// [[controllers.LABEL.block]]; `entry_where` is the controller entry's FILE:LINE.
std::shared_ptr<const BlockDiagramSpec> read_blocks(const TomlReader& r, const std::string& key, const toml::value& blocks,
                                                    const std::string& entry_where, const std::filesystem::path& base_dir) {
  auto spec = std::make_shared<BlockDiagramSpec>();
  spec->where = entry_where;
  if (!blocks.is_array() || blocks.as_array().empty()) {
    r.fail(blocks, key, "expected [[" + key + "]] tables (name, type, input, ...)");
  }
  std::size_t index = 0;
  for (const auto& bt : blocks.as_array()) spec->blocks.push_back(read_block(r, bt, fmt::format("{}[{}]", key, ++index), base_dir));
  return spec;
}

/// One controller parameter from the study: stored with its FILE:LINE; a `path` parameter of
/// the type's schema is resolved against the study's folder, a `block tables` one read as a
/// block diagram.
void read_controller_parameter(const TomlReader& r, const ControllerEntry& entry, const ParameterSchema* schema,
                               const std::string& name, const toml::value& v, const std::string& key,
                               const std::filesystem::path& base_dir, ControllerParameters& out) {
  const std::string at = fmt::format("{}:{}", r.source(), v.location().line());
  const ParameterInfo* info = schema ? schema->find(name) : nullptr;
  if (info && info->kind == ParameterKind::kPath) {
    out.set(name, resolve(base_dir, r.string(v, key)), at);
    return;
  }
  if (info && info->kind == ParameterKind::kBlocks) {
    out.set(name, read_blocks(r, key, v, entry.where, base_dir), at);
    return;
  }
  if (v.is_floating()) out.set(name, v.as_floating(), at);
  else if (v.is_integer()) out.set(name, static_cast<long long>(v.as_integer()), at);
  else if (v.is_boolean()) out.set(name, v.as_boolean(), at);
  else if (v.is_string()) out.set(name, v.as_string().str, at);
  else r.fail(v, key, "controller parameters are numbers, booleans or strings");
}

ControllerEntry read_controller(const TomlReader& r, const std::string& label, const toml::value& t,
                                const std::filesystem::path& base_dir) {
  const std::string where = "controllers." + label;
  if (!valid_label(label)) {
    r.fail(t, where, "labels may hold letters, digits, '-', '_', '.', '+' (at most 64)");
  }
  r.table(t, where);
  ControllerEntry e;
  e.label = label;
  e.where = fmt::format("{}:{}", r.source(), t.location().line());
  const toml::value* type_v = r.find(t, "type");
  const toml::value* plugin_v = r.find(t, "plugin");
  const ParameterSchema* schema = nullptr;
  if (plugin_v) {
    e.spec.plugin = resolve_plugin(r, *plugin_v, where + ".plugin", base_dir, r.string(*plugin_v, where + ".plugin"));
    e.spec.type = type_v ? r.string(*type_v, where + ".type") : "plugin";
  } else {
    if (!type_v) {
      r.fail(t, where, "missing key 'type' (" + controller_type_list() + ") or 'plugin' (path of a plug-in .so)");
    }
    e.spec.type = r.string(*type_v, where + ".type");
    const ControllerType* type = find_controller_type(e.spec.type);
    if (!type && e.spec.type == kPythonControllerType) {  // the rths command, the MEX: embed Python
      std::string why;
      if (!load_python_support(&why)) r.fail(*type_v, where + ".type", "a controller written in Python needs " + why);
      type = find_controller_type(e.spec.type);
    }
    if (!type) {
      r.fail(*type_v, where + ".type",
             "unknown controller type '" + e.spec.type + "'; expected " + controller_type_list() +
                 "; a plug-in goes under its own key: plugin = \"path/to/plugin.so\"");
    }
    schema = &type->parameters;
  }
  e.spec.parameters = ControllerParameters(fmt::format("controller '{}' ({})", label, e.spec.type));
  for (const auto& [k, v] : t.as_table()) {
    const std::string key = where + "." + k;
    if (k == "type" || k == "plugin") continue;
    if (k == "plant_gain") {
      e.plant_gain = r.number(v, key);
      if (!(*e.plant_gain > 0.0)) r.fail(v, key, "expected > 0");
    } else if (k == "fidelity") {
      const auto f = parse_fidelity(r.string(v, key));
      if (!f) r.fail(v, key, "got '" + v.as_string().str + "', expected exact or simulink");
      e.fidelity = f;
    } else if (k == "tracking_signal") {
      const auto s = parse_tracking_signal(r.string(v, key));
      if (!s) r.fail(v, key, "got '" + v.as_string().str + "', expected measured or estimate");
      e.tracking_signal = s;
      e.tracking_where = fmt::format("{}:{}", r.source(), v.location().line());
    } else {
      // Everything else is the controller's own parameter, checked against its schema when built.
      read_controller_parameter(r, e, schema, k, v, key, base_dir, e.spec.parameters);
    }
  }
  // A block diagram's messages about its output name the key by its full path and its own line.
  if (const auto* block = e.spec.parameters.value("block")) {
    if (const auto* d = std::get_if<std::shared_ptr<const BlockDiagramSpec>>(block); d && *d) {
      auto named = std::make_shared<BlockDiagramSpec>(**d);
      named->output_key = where + ".output";
      named->output_where = e.spec.parameters.where("output");
      e.spec.parameters.set("block", std::shared_ptr<const BlockDiagramSpec>(std::move(named)), e.spec.parameters.where("block"));
    }
  }
  return e;
}

/// Builds the entry's controller once (plug-ins are loaded here), with the file and line in any
/// message; the campaign uses this object for every run.
void build_controller(Study& s, const std::string& study_tracking_where, ControllerEntry& c) {
  try {
    c.controller = make_controller(c.spec, ControllerContext{});
  } catch (const InputError& e) {  // a plug-in that does not load, a parameter its schema refuses
    const std::string what = e.what();
    if (what.rfind(c.where.substr(0, c.where.find(':') + 1), 0) == 0) throw;  // it names the study's line already
    throw InputError(fmt::format("{}: controller '{}': {}", c.where, c.label, what));
  }
  const ControllerType* type = c.spec.plugin.empty() ? find_controller_type(c.spec.type) : nullptr;
  if (type && type->design_warnings) {
    for (const auto& w : type->design_warnings(*c.controller)) {
      s.warnings.push_back(fmt::format("{}: controller '{}' ({}) {}", c.where, c.label, c.spec.type, w));
    }
  }
  const auto tracking = c.tracking_signal.value_or(s.tracking_signal);
  if (tracking == TrackingSignal::kEstimate && c.controller->tracking_estimate_signal() < 0) {
    throw InputError(fmt::format("{}: key 'tracking_signal': 'estimate' applies to controller '{}' ({}), which "
                                 "reports no tracking estimate",
                                 c.tracking_where.empty() ? study_tracking_where : c.tracking_where, c.label,
                                 c.spec.type));
  }
}

}  // namespace

std::vector<std::string> Study::varying_parameters() const {
  std::vector<std::string> out;
  for (const auto& p : parameters) {
    if (p.distribution.varies()) out.push_back(p.name);
  }
  return out;
}

std::string Study::hash() const {
  return identity_hash.empty() ? fmt::format("{:016x}", stable_hash(text)) : identity_hash;
}

Study Study::from_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open study file '" + path.string() + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  Study s = from_text(buf.str(), path.string(), path.parent_path());
  s.path = path;
  return s;
}

namespace {

/// Offset of the first byte that is not part of valid UTF-8 (or NUL), or npos.
std::size_t invalid_utf8_at(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (c == 0 || len == 0 || (len == 2 && c < 0xc2) || i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return i;
    }
    i += len;
  }
  return std::string::npos;
}

}  // namespace

namespace {

/// The parsed TOML document, or InputError naming the file (and line, for syntax errors).
/// Deepest nesting of arrays and inline tables allowed: the TOML parser recurses once per level,
/// so a file of thousands of '[' would overflow the stack. Study files nest at most 3.
constexpr int kMaxTomlNesting = 64;

/// Offset of the first '[' or '{' that opens a level deeper than kMaxTomlNesting, outside strings
/// and comments; npos when there is none.
std::size_t too_deep_at(const std::string& text) {
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '#') {  // a comment, to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {  // a string: basic or literal, one line or three quotes
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      i += multi ? 3 : 1;
      while (i < text.size()) {
        if (c == '"' && text[i] == '\\') {
          i += 2;
          continue;
        }
        if (multi ? text.compare(i, 3, std::string(3, c)) == 0 : (text[i] == c || text[i] == '\n')) break;
        ++i;
      }
      if (multi) i += 2;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxTomlNesting) return i;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return std::string::npos;
}

toml::value parse_toml(const std::string& text, const std::string& source_name) {
  // TOML is UTF-8; checking first also keeps malformed bytes away from the parser.
  if (const auto at = invalid_utf8_at(text); at != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    throw InputError(fmt::format("{}:{}: not valid UTF-8 text (byte {}); study files are UTF-8 TOML", source_name,
                                 line, at + 1));
  }
  if (const auto at = too_deep_at(text); at != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    throw InputError(fmt::format("{}:{}: arrays or inline tables nested more than {} deep", source_name, line,
                                 kMaxTomlNesting));
  }
  try {
    std::istringstream in(text);
    return toml::parse(in, source_name);
  } catch (const toml::syntax_error& e) {
    throw InputError("study file '" + source_name + "' is not valid TOML:\n" + e.what());
  } catch (const std::exception& e) {
    throw InputError("study file '" + source_name + "': " + e.what());
  }
}

/// What later parts of the reader need from the top level, besides the Study's fields.
struct TopLevel {
  double intensity = 0.4;        ///< scale on motions without their own
  std::size_t method_line = 1;   ///< lines, for messages of later checks
  std::size_t samples_line = 1;
  std::string tracking_where;    ///< FILE:LINE of the study's tracking_signal
};

/// name, seed, samples, nominal_sample, method, fidelity, tracking_signal, intensity, output.
TopLevel read_top_level(const TomlReader& r, const toml::value& root, Study& s) {
  TopLevel top;
  const toml::value* v = nullptr;
  if ((v = r.find(root, "name"))) s.name = r.string(*v, "name");
  if (!valid_label(s.name)) {
    r.fail_at(v ? v->location().line() : 1, "name",
              v ? "letters, digits, '-', '_', '.', '+' (at most 64)" : "required; letters, digits, '-', '_', '.', '+'");
  }
  if ((v = r.find(root, "seed"))) s.seed = r.count(*v, "seed");
  const toml::value* samples = r.find(root, "samples");
  if (samples) s.perturbed_samples = r.count(*samples, "samples");
  if ((v = r.find(root, "nominal_sample"))) s.nominal_sample = r.boolean(*v, "nominal_sample");
  if ((v = r.find(root, "method"))) {
    const auto m = parse_sampling_method(r.string(*v, "method"));
    if (!m) {
      r.fail(*v, "method", "got '" + v->as_string().str + "', expected monte-carlo, latin-hypercube, sobol, saltelli or file");
    }
    s.method = *m;
    top.method_line = v->location().line();
  }
  // A design file's rows are its samples (read_design counts them).
  if (s.num_samples() == 0 && s.method != SamplingMethod::kFile) {
    r.fail_at(samples ? samples->location().line() : 1, "samples",
              "the study has no samples (samples = 0 and nominal_sample = false)");
  }
  if (s.perturbed_samples > 10'000'000) r.fail(*samples, "samples", "at most 10000000");
  top.samples_line = samples ? samples->location().line() : 1;
  if ((v = r.find(root, "fidelity"))) {
    const auto f = parse_fidelity(r.string(*v, "fidelity"));
    if (!f) r.fail(*v, "fidelity", "got '" + v->as_string().str + "', expected exact or simulink");
    s.fidelity = *f;
  }
  top.tracking_where = r.source() + ":1";
  if ((v = r.find(root, "tracking_signal"))) {
    const auto t = parse_tracking_signal(r.string(*v, "tracking_signal"));
    if (!t) r.fail(*v, "tracking_signal", "got '" + v->as_string().str + "', expected measured or estimate");
    s.tracking_signal = *t;
    top.tracking_where = fmt::format("{}:{}", r.source(), v->location().line());
  }
  if ((v = r.find(root, "intensity"))) top.intensity = r.number(*v, "intensity");
  s.output = s.name + ".h5";
  if ((v = r.find(root, "output"))) s.output = r.string(*v, "output");
  return top;
}

/// method = "file", design = "plants.csv": the plants of a design file, one sample per row; the
/// parameters it names are the study's columns beside the benchmark's four (those it does not
/// name keep their nominal values, so every parameter is fixed for the sampler).
void read_design(const TomlReader& r, const toml::value& root, const TopLevel& top, const std::filesystem::path& base_dir,
                 Study& s) {
  const toml::value* d = r.find(root, "design");
  if (s.method != SamplingMethod::kFile) {
    if (d) r.fail(*d, "design", "a design file needs method = \"file\"");
    return;
  }
  if (!d) r.fail_at(top.method_line, "method", "method = \"file\" needs design = \"plants.csv\" (one row per plant)");
  if (const toml::value* v = r.find(root, "samples")) {
    r.fail(*v, "samples", "method = \"file\" has one sample per row of its design file; remove samples");
  }
  if (const toml::value* v = r.find(root, "parameters")) {
    r.fail(*v, "parameters", "method = \"file\" takes the plants from its design file; remove [parameters.*]");
  }
  s.design = resolve(base_dir, r.string(*d, "design"));
  try {
    s.design_plants = DesignFile::read(s.design);
  } catch (const InputError& e) {
    r.fail(*d, "design", e.what());
  }
  s.perturbed_samples = s.design_plants.rows.size();
  if (!r.find(root, "nominal_sample")) s.nominal_sample = false;  // the file's rows are the samples
}

/// The parameters of a study with a design file: the benchmark's four and any other the file
/// names, each fixed at its nominal value for the sampler (the campaign sets the file's values).
std::vector<ParameterSpec> design_parameters(const Study& s) {
  std::vector<ParameterSpec> out;
  for (const auto& info : plant_parameter_schema()) {
    const auto& cols = s.design_plants.columns;
    if (info.in_benchmark() || std::find(cols.begin(), cols.end(), info.name) != cols.end()) {
      out.push_back({info.name, info.unit, Distribution::fixed(info.nominal)});
    }
  }
  return out;
}

/// [parameters.*]: the benchmark's normals unless the study says otherwise; then the Saltelli
/// design's size.
void read_parameters(const TomlReader& r, const toml::value& root, const TopLevel& top, Study& s) {
  if (s.method == SamplingMethod::kFile) {
    s.parameters = design_parameters(s);
    return;
  }
  s.parameters = default_parameters();
  if (const toml::value* v = r.find(root, "parameters")) {
    r.table(*v, "parameters");
    std::set<std::string> known;
    for (const auto& p : plant_parameter_schema()) known.insert(p.name);
    r.check_keys(*v, known, "parameters");
    // The benchmark's four keep their place; an optional parameter with a table joins after them,
    // in the schema's order (so every existing study keeps its columns and samples).
    for (const auto& info : plant_parameter_schema()) {
      const toml::value* t = r.find(*v, info.name);
      if (!t) continue;
      if (!info.in_benchmark()) s.parameters.push_back({info.name, info.unit, Distribution::fixed(info.nominal)});
      auto it = std::find_if(s.parameters.begin(), s.parameters.end(), [&](const ParameterSpec& p) { return p.name == info.name; });
      r.table(*t, "parameters." + info.name);
      it->distribution = read_distribution(r, *t, "parameters." + info.name);
      const Distribution& d = it->distribution;
      std::string why;
      const bool bad_fixed = d.kind == Distribution::Kind::kFixed && !info.IsValidValue(d.value, &why);
      const bool bad_lower = info.positive &&
                             (d.kind == Distribution::Kind::kUniform || d.kind == Distribution::Kind::kTruncatedNormal) &&
                             !info.IsValidValue(d.lower, &why);
      if (bad_fixed || bad_lower) r.fail(*t, "parameters." + info.name, why);
    }
  }
  if (s.method != SamplingMethod::kSaltelli) return;
  const std::size_t d = s.varying_parameters().size();
  if (d == 0) r.fail_at(top.method_line, "method", "saltelli needs at least one varying parameter");
  if (s.perturbed_samples < 2) {
    r.fail_at(top.samples_line, "samples",
              fmt::format("method saltelli needs a base size of at least 2 (got {})", s.perturbed_samples));
  }
  s.saltelli_base = s.perturbed_samples;
  s.perturbed_samples = s.saltelli_base * (d + 2);
  if (s.perturbed_samples > 10'000'000) {
    r.fail_at(top.samples_line, "samples",
              fmt::format("a saltelli design of {} plants is over the limit of 10000000", s.perturbed_samples));
  }
}

/// [controllers.*], in the order they appear in the file.
void read_controllers(const TomlReader& r, const toml::value& root, const std::filesystem::path& base_dir, Study& s) {
  const toml::value* v = r.find(root, "controllers");
  if (!v) r.fail_at(1, "controllers", "required, e.g. [controllers.PI-P] with type = \"pi-p\"");
  r.table(*v, "controllers");
  std::vector<std::pair<std::size_t, ControllerEntry>> ordered;
  for (const auto& [label, t] : v->as_table()) {
    ordered.emplace_back(t.location().line(), read_controller(r, label, t, base_dir));
  }
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, e] : ordered) s.controllers.push_back(std::move(e));
  if (s.controllers.empty()) r.fail(*v, "controllers", "at least one controller is needed");
}

void read_cases(const TomlReader& r, const toml::value& root, const std::filesystem::path& base_dir, Study& s) {
  const toml::value* v = r.find(root, "cases");
  if (!v) {
    for (int c = 1; c <= 4; ++c) s.cases.push_back({std::to_string(c), std::to_string(c)});
    return;
  }
  if (!v->is_array() || v->as_array().empty()) r.fail(*v, "cases", "expected a non-empty array of 1-4 or case-file paths");
  std::set<std::string> groups;
  for (const auto& c : v->as_array()) {
    if (c.is_integer()) {
      const auto n = c.as_integer();
      if (n < 1 || n > 4) r.fail(c, "cases", fmt::format("unknown benchmark case {}; expected 1, 2, 3 or 4", n));
      s.cases.push_back({std::to_string(n), std::to_string(n)});
    } else if (c.is_string()) {
      const std::string p = c.as_string().str;
      const std::string label = std::filesystem::path(p).stem().string();
      if (!valid_label(label)) r.fail(c, "cases", "case file names may hold letters, digits, '-', '_', '.', '+'");
      s.cases.push_back({label, resolve(base_dir, p)});
    } else {
      r.fail(c, "cases", "expected 1-4 or a case-file path");
    }
    // Labels name the results file's groups (case_group_name): two that map to one are refused.
    if (!groups.insert(case_group_name(s.cases.back().label)).second) {
      r.fail(c, "cases", "'" + s.cases.back().label + "' appears twice (or as both N and caseN)");
    }
  }
}

MotionEntry read_motion(const TomlReader& r, const toml::value& m, double intensity, const std::filesystem::path& base_dir,
                        std::vector<std::string>& notes) {
  MotionEntry e;
  e.intensity = intensity;
  std::string name;
  if (m.is_string()) {
    name = m.as_string().str;
  } else if (m.is_table()) {
    r.check_keys(m, {"name", "intensity"}, "motions");
    const toml::value* n = r.find(m, "name");
    if (!n) r.fail(m, "motions", "a motion table needs 'name'");
    name = r.string(*n, "motions.name");
    if (const toml::value* i = r.find(m, "intensity")) e.intensity = r.number(*i, "motions.intensity");
  } else {
    r.fail(m, "motions", "expected a motion name, a file path or { name = ..., intensity = ... }");
  }
  if (GroundMotion::is_benchmark_name(name)) {
    e.label = name;
    e.source = name;
    return e;
  }
  e.source = resolve(base_dir, name);
  e.label = std::filesystem::path(name).stem().string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(e.source, ec)) {
    const auto absolute = std::filesystem::absolute(e.source, ec);
    const bool relative = !std::filesystem::path(name).is_absolute() && !base_dir.empty();
    r.fail(m, "motions", "motion file '" + name + "' not found: looked for " + (ec ? e.source : absolute.string()) +
                             (relative ? " (relative to the study's folder)" : "") +
                             (std::filesystem::exists(e.source, ec) ? ", which is not a regular file" : "") +
                             "; a motion is el-centro, kobe, morgan-hill, chirp or an existing file");
  }
  if (!valid_label(e.label)) r.fail(m, "motions", "motion file names may hold letters, digits, '-', '_', '.', '+'");
  // Read now, so that a bad file is reported at the study's line and what its reader passed over
  // (a header line) is said once, as the study's notes; the campaign runs this record.
  try {
    e.record = std::make_shared<const GroundMotion>(GroundMotion::from_file(e.source));
    for (const auto& note : e.record->notes()) notes.push_back(fmt::format("{}:{}: {}", r.source(), m.location().line(), note));
  } catch (const InputError& error) {
    r.fail(m, "motions", error.what());
  }
  return e;
}

void read_motions(const TomlReader& r, const toml::value& root, double intensity, const std::filesystem::path& base_dir,
                  Study& s) {
  const toml::value* v = r.find(root, "motions");
  if (!v) {
    s.motions.push_back({"el-centro", "el-centro", intensity, nullptr});
    return;
  }
  if (!v->is_array() || v->as_array().empty()) r.fail(*v, "motions", "expected a non-empty array");
  std::set<std::string> seen;
  for (const auto& m : v->as_array()) {
    s.motions.push_back(read_motion(r, m, intensity, base_dir, s.notes));
    if (!seen.insert(s.motions.back().label).second) {
      r.fail(m, "motions", "'" + s.motions.back().label + "' appears twice");
    }
  }
}

void read_histories(const TomlReader& r, const toml::value& root, Study& s) {
  const toml::value* v = r.find(root, "histories");
  if (!v) return;
  r.table(*v, "histories");
  r.check_keys(*v, {"keep", "count", "criterion", "max_total"}, "histories");
  if (const toml::value* c = r.find(*v, "max_total")) {
    const auto n = r.count(*c, "histories.max_total");
    if (n > 10000) r.fail(*c, "histories.max_total", "expected 0..10000");
    s.histories.max_total = static_cast<std::size_t>(n);
  }
  const toml::value* k = r.find(*v, "keep");
  if (k) {
    const std::string keep = r.string(*k, "histories.keep");
    if (keep == "none") s.histories.keep = HistoryPolicy::Keep::kNone;
    else if (keep == "nominal") s.histories.keep = HistoryPolicy::Keep::kNominal;
    else if (keep == "worst") s.histories.keep = HistoryPolicy::Keep::kWorst;
    else r.fail(*k, "histories.keep", "got '" + keep + "', expected none, nominal or worst");
  }
  if (const toml::value* c = r.find(*v, "count")) {
    const auto n = r.count(*c, "histories.count");
    if (n < 1 || n > 100) r.fail(*c, "histories.count", "expected 1..100");
    s.histories.count = static_cast<int>(n);
  }
  if (const toml::value* c = r.find(*v, "criterion")) {
    const std::string j = r.string(*c, "histories.criterion");
    const auto criterion = parse_criterion(j);
    if (!criterion || j[0] != 'J') r.fail(*c, "histories.criterion", "got '" + j + "', expected " + criterion_range_text());
    s.histories.criterion = *criterion;
  }
  if (s.histories.keep == HistoryPolicy::Keep::kNominal && !s.nominal_sample) {
    r.fail(*k, "histories.keep", "'nominal' needs nominal_sample = true");
  }
}

void read_stability(const TomlReader& r, const toml::value& root, Study& s) {
  const toml::value* v = r.find(root, "stability");
  if (!v) return;
  r.table(*v, "stability");
  r.check_keys(*v, {"delay_tolerance", "max_delay_ms"}, "stability");
  if (const toml::value* t = r.find(*v, "delay_tolerance")) s.stability.delay_tolerance = r.boolean(*t, "stability.delay_tolerance");
  if (const toml::value* m = r.find(*v, "max_delay_ms")) {
    s.stability.tolerance.max_delay_ms = r.number(*m, "stability.max_delay_ms");
    std::string why;
    if (!s.stability.tolerance.IsValid(&why)) r.fail(*m, "stability.max_delay_ms", why);
  }
}

}  // namespace

std::vector<std::filesystem::path> Study::named_files() const {
  const Study& s = *this;
  std::vector<std::filesystem::path> files;
  for (const auto& c : s.cases) {
    const bool benchmark = c.source.size() == 1 && c.source[0] >= '1' && c.source[0] <= '4';
    if (!benchmark) files.push_back(c.source);
  }
  for (const auto& m : s.motions) {
    if (!GroundMotion::is_benchmark_name(m.source)) files.push_back(m.source);
  }
  if (!s.design.empty()) files.push_back(s.design);
  for (const auto& c : s.controllers) {
    if (!c.spec.plugin.empty()) files.push_back(c.spec.plugin);
    const ControllerType* type = c.spec.plugin.empty() ? find_controller_type(c.spec.type) : nullptr;
    if (!type) continue;
    for (const auto& p : type->parameters.parameters()) {
      if (!c.spec.parameters.has(p.name)) continue;
      if (p.kind == ParameterKind::kPath) files.push_back(c.spec.parameters.text(p.name, ""));
      if (p.kind != ParameterKind::kBlocks) continue;
      for (const auto& b : c.spec.parameters.diagram(p.name, nullptr)->blocks) {
        if (!b.file.empty()) files.push_back(b.file);
      }
    }
  }
  return files;
}

namespace {

/// FNV-1a 64 of the text and, for every file the study names, its path as resolved and a hash of
/// its bytes: editing a motion file or a .mat file makes another study, as editing the text does.
std::string compute_identity_hash(const Study& s, const std::string& source_name) {
  const auto files = s.named_files();
  if (files.empty()) return fmt::format("{:016x}", stable_hash(s.text));  // as before files counted
  std::string identity = s.text;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw InputError("study file '" + source_name + "': cannot read '" + f.string() + "'");
    std::stringstream bytes;
    bytes << in.rdbuf();
    identity += fmt::format("\n#file {} {:016x}", f.string(), stable_hash(bytes.str()));
  }
  return fmt::format("{:016x}", stable_hash(identity));
}

}  // namespace

Study Study::from_text(const std::string& text, const std::string& source_name,
                       const std::filesystem::path& base_dir) {
  const TomlReader r(source_name);
  const toml::value root = parse_toml(text, source_name);
  r.check_keys(root, {"name", "seed", "samples", "nominal_sample", "method", "design", "cases", "motions",
                      "intensity", "fidelity", "tracking_signal", "output", "parameters", "controllers", "histories",
                      "tune", "reliability", "stability"},
               "");
  Study s;
  s.text = text;
  const TopLevel top = read_top_level(r, root, s);
  read_design(r, root, top, base_dir, s);
  read_parameters(r, root, top, s);
  read_controllers(r, root, base_dir, s);
  read_cases(r, root, base_dir, s);
  read_motions(r, root, top.intensity, base_dir, s);
  read_histories(r, root, s);
  read_stability(r, root, s);
  s.tune = read_tune_table(r, root, s.controllers);
  s.reliability = read_reliability_table(r, root, !s.varying_parameters().empty());
  for (auto& c : s.controllers) build_controller(s, top.tracking_where, c);
  s.identity_hash = compute_identity_hash(s, source_name);
  return s;
}

}  // namespace rths
