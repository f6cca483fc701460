#include "rths/control/block_diagram.hpp"

#include <numeric>

#include <cmath>
#include <complex>
#include <fmt/core.h>
#include <map>

#include "rths/error.hpp"

namespace rths {
namespace {

const char* const kInputNames[BlockDiagram::kNumInputSignals] = {"x_d", "v_d", "a_d", "x_m", "f_m"};

[[noreturn]] void fail(const BlockSpec& b, const std::string& what) {
  throw InputError(fmt::format("{}: block '{}' ({}): {}", b.where, b.name, b.type, what));
}

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

/// Controllable canonical form of num/den (descending powers, den[0] ≠ 0, proper).
void canonical_form(const BlockSpec& b, Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C, Eigen::MatrixXd& D) {
  if (b.den.empty() || b.den[0] == 0.0) fail(b, "den must start with a nonzero coefficient");
  if (b.num.empty()) fail(b, "num is empty");
  if (b.num.size() > b.den.size()) {
    fail(b, fmt::format("improper transfer function: num has degree {} above den's {} (a {} block must be proper)",
                        b.num.size() - 1, b.den.size() - 1, b.domain == "z" ? "causal" : "realisable"));
  }
  for (double v : b.num) if (!std::isfinite(v)) fail(b, "num has a non-finite coefficient");
  for (double v : b.den) if (!std::isfinite(v)) fail(b, "den has a non-finite coefficient");
  const auto n = static_cast<long>(b.den.size() - 1);
  std::vector<double> a(b.den.size()), num(b.den.size(), 0.0);
  for (std::size_t i = 0; i < b.den.size(); ++i) a[i] = b.den[i] / b.den[0];
  for (std::size_t i = 0; i < b.num.size(); ++i) num[b.den.size() - b.num.size() + i] = b.num[i] / b.den[0];
  A = Eigen::MatrixXd::Zero(n, n);
  B = Eigen::MatrixXd::Zero(n, 1);
  C = Eigen::MatrixXd::Zero(1, n);
  D = Eigen::MatrixXd::Constant(1, 1, num[0]);
  for (long j = 0; j < n; ++j) {
    A(0, j) = -a[static_cast<std::size_t>(j + 1)];
    C(0, j) = num[static_cast<std::size_t>(j + 1)] - a[static_cast<std::size_t>(j + 1)] * num[0];
    if (j + 1 < n) A(j + 1, j) = 1.0;
  }
  if (n > 0) B(0, 0) = 1.0;
}

/// Tustin's rule on a continuous state-space system at step h: the discrete system with the
/// transfer function G((2/h)(z − 1)/(z + 1)).
void tustin(Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C, Eigen::MatrixXd& D, double h, const BlockSpec& b) {
  const long n = A.rows();
  if (n == 0) return;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd lhs = I - 0.5 * h * A;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(lhs);
  if (!lu.isInvertible()) fail(b, "Tustin's rule is singular here (a pole at s = 2/dt)");
  const Eigen::MatrixXd M = lu.inverse();
  const Eigen::MatrixXd Ad = M * (I + 0.5 * h * A);
  const Eigen::MatrixXd Bd = M * B * h;
  const Eigen::MatrixXd Cd = C * M;
  const Eigen::MatrixXd Dd = D + C * M * B * (0.5 * h);
  A = Ad;
  B = Bd;
  C = Cd;
  D = Dd;
}

/// ts / dt as a whole number of loop steps, or fail.
long long period_of(const BlockSpec& b, double dt_s) {
  if (!b.has_ts) return 1;
  const double steps = b.ts_s / dt_s;
  const double whole = std::round(steps);
  if (!(b.ts_s > 0.0) || whole < 1.0 || std::fabs(steps - whole) > 1e-9 * whole) {
    fail(b, fmt::format("ts = {} s is not a multiple of the loop step dt = {} s (ts/dt = {})", b.ts_s, dt_s, steps));
  }
  return static_cast<long long>(whole);
}

}  // namespace

BlockDiagram::BlockDiagram(const BlockDiagramSpec& spec, double dt_s) {
  if (spec.blocks.empty()) throw InputError(spec.where + ": a blocks controller needs at least one [[...block]]");
  if (static_cast<int>(spec.blocks.size()) > kMaxBlocks) {
    throw InputError(fmt::format("{}: {} blocks; at most {}", spec.where, spec.blocks.size(), kMaxBlocks));
  }
  const SignalIndex signal = signal_index(spec);
  std::string known;
  for (const auto& [name, index] : signal) known += (known.empty() ? "" : ", ") + name;
  std::vector<Block> compiled;
  for (const BlockSpec& s : spec.blocks) compiled.push_back(compile_block(s, signal, known, dt_s));
  const std::vector<std::size_t> order = evaluation_order(compiled, spec.where);
  const std::vector<int> renumbered = lay_out(compiled, order);
  const std::string& output_where = spec.output_where.empty() ? spec.where : spec.output_where;
  if (spec.output.empty()) {
    throw InputError(output_where + ": missing key '" + spec.output_key + "' (the signal that is the command y_gc)");
  }
  const auto out = signal.find(spec.output);
  if (out == signal.end()) {
    throw InputError(output_where + ": key '" + spec.output_key + "': unknown signal '" + spec.output + "'; the signals are " +
                     known);
  }
  output_ = renumbered[static_cast<std::size_t>(out->second)];
}

BlockDiagram::SignalIndex BlockDiagram::signal_index(const BlockDiagramSpec& spec) {
  SignalIndex signal;
  for (int i = 0; i < kNumInputSignals; ++i) signal[kInputNames[i]] = i;
  for (std::size_t i = 0; i < spec.blocks.size(); ++i) {
    const BlockSpec& b = spec.blocks[i];
    if (b.name.empty()) fail(b, "missing key 'name'");
    if (signal.count(b.name)) {
      fail(b, signal[b.name] < kNumInputSignals ? "its name is one of the input signals x_d, v_d, a_d, x_m, f_m"
                                                : "another block has this name");
    }
    signal[b.name] = kNumInputSignals + static_cast<int>(i);
  }
  return signal;
}

BlockDiagram::Block BlockDiagram::compile_block(const BlockSpec& s, const SignalIndex& signal, const std::string& known,
                                                double dt_s) {
  Block b;
  b.name = s.name;
  b.where = s.where;
  for (const auto& raw : s.inputs) {
    std::string name = raw;
    bool negate = false;
    if (!name.empty() && (name[0] == '-' || name[0] == '+')) {
      if (s.type != "sum") fail(s, "a sign before an input ('" + raw + "') is for sum blocks");
      negate = name[0] == '-';
      name = name.substr(1);
    }
    const auto it = signal.find(name);
    if (it == signal.end()) fail(s, "unknown signal '" + name + "'; the signals are " + known);
    b.in.push_back(it->second);
    b.negate.push_back(negate);
  }
  auto single_input = [&] {
    if (b.in.size() != 1) fail(s, fmt::format("takes one input (input = \"...\"), got {}", b.in.size()));
  };
  if (s.type == "gain") {
    single_input();
    if (!std::isfinite(s.gain)) fail(s, "gain must be finite");
    b.kind = Kind::kGain;
    b.gain = s.gain;
  } else if (s.type == "sum") {
    if (b.in.empty()) fail(s, "needs inputs, e.g. inputs = [\"lead\", \"-x_m\"]");
    b.kind = Kind::kSum;
  } else if (s.type == "saturation") {
    single_input();
    if (!(s.lower < s.upper) || !std::isfinite(s.lower) || !std::isfinite(s.upper)) {
      fail(s, fmt::format("needs finite lower < upper, got lower = {}, upper = {}", s.lower, s.upper));
    }
    b.kind = Kind::kSaturation;
    b.lower = s.lower;
    b.upper = s.upper;
  } else if (s.type == "ad" || s.type == "da") {
    single_input();
    if (!(s.converters.range > 0.0) || !(s.converters.resolution > 0.0) || !std::isfinite(s.converters.range) ||
        !std::isfinite(s.converters.resolution)) {
      fail(s, "range and resolution must be > 0");
    }
    b.kind = s.type == "ad" ? Kind::kAd : Kind::kDa;
    b.converter = Converter(s.converters);
  } else if (s.type == "transfer-function") {
    single_input();
    compile_transfer_function(s, dt_s, b);
  } else if (s.type == "state-space") {
    compile_state_space(s, dt_s, b);
  } else {
    fail(s, "unknown block type; expected gain, sum, saturation, ad, da, transfer-function or state-space");
  }
  if (b.kind == Kind::kContinuous || b.kind == Kind::kDiscrete) {
    b.states = static_cast<int>(b.A.rows());
    if (b.states > kMaxStates) fail(s, fmt::format("{} states; at most {} per block", b.states, kMaxStates));
    b.feedthrough = b.D.cwiseAbs().maxCoeff() != 0.0;
  }
  return b;
}

void BlockDiagram::compile_transfer_function(const BlockSpec& s, double dt_s, Block& b) {
  if (s.domain != "s" && s.domain != "z") fail(s, "domain must be \"s\" or \"z\", got '" + s.domain + "'");
  if (!s.discretize.empty() && (s.discretize != "tustin" || s.domain != "s")) {
    fail(s, "discretize = \"tustin\" applies to s-domain transfer functions only");
  }
  if (s.domain == "s" && s.has_ts) fail(s, "ts is for z-domain transfer functions and discrete state-space blocks");
  canonical_form(s, b.A, b.B, b.C, b.D);
  if (s.domain == "z") {
    b.kind = Kind::kDiscrete;
    b.period_ticks = period_of(s, dt_s);
  } else if (s.discretize == "tustin" && b.A.rows() == 1) {
    // First order: the benchmark's own Tustin filter (tustin_filter.hpp), so that PI-P
    // written as blocks runs the same arithmetic as the built-in PI-P.
    std::vector<double> num(2, 0.0);
    for (std::size_t i = 0; i < s.num.size(); ++i) num[2 - s.num.size() + i] = s.num[i];
    try {
      b.tustin = TustinFilter(num[0], num[1], s.den[0], s.den[1], dt_s);
    } catch (const std::invalid_argument&) {
      fail(s, "Tustin's rule is singular here (a pole at s = 2/dt)");
    }
    b.kind = Kind::kTustin1;
  } else if (s.discretize == "tustin") {
    tustin(b.A, b.B, b.C, b.D, dt_s, s);
    b.kind = Kind::kDiscrete;
  } else {
    b.kind = Kind::kContinuous;
  }
}

void BlockDiagram::compile_state_space(const BlockSpec& s, double dt_s, Block& b) {
  const long n = s.a.rows(), m = static_cast<long>(b.in.size());
  if (m == 0) fail(s, "needs inputs (input = \"x_m\" or inputs = [\"lead\", \"x_m\"])");
  if (s.a.rows() != s.a.cols()) fail(s, fmt::format("A is {}x{}; it must be square", s.a.rows(), s.a.cols()));
  if (s.b.rows() != n || s.b.cols() != m) fail(s, fmt::format("B is {}x{}; expected {}x{} ({} states, {} inputs)", s.b.rows(), s.b.cols(), n, m, n, m));
  if (s.c.rows() != 1 || s.c.cols() != n) fail(s, fmt::format("C is {}x{}; expected 1x{} (one output)", s.c.rows(), s.c.cols(), n));
  if (s.d.rows() != 1 || s.d.cols() != m) fail(s, fmt::format("D is {}x{}; expected 1x{}", s.d.rows(), s.d.cols(), m));
  if (!all_finite(s.a) || !all_finite(s.b) || !all_finite(s.c) || !all_finite(s.d)) fail(s, "A, B, C and D must be finite");
  b.A = s.a;
  b.B = s.b;
  b.C = s.c;
  b.D = s.d;
  if (s.has_ts) {
    b.kind = Kind::kDiscrete;
    b.period_ticks = period_of(s, dt_s);
  } else {
    b.kind = Kind::kContinuous;
  }
}

std::vector<std::size_t> BlockDiagram::evaluation_order(const std::vector<Block>& compiled, const std::string& where) {
  // A block after every block whose output it passes through at the same instant (Kahn's
  // algorithm); what is left is an algebraic loop.
  const std::size_t nb = compiled.size();
  std::vector<int> pending(nb, 0);
  std::vector<std::vector<std::size_t>> users(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    if (!compiled[i].feedthrough) continue;
    for (int s : compiled[i].in) {
      if (s < kNumInputSignals) continue;
      users[static_cast<std::size_t>(s - kNumInputSignals)].push_back(i);
      ++pending[i];
    }
  }
  std::vector<std::size_t> order, ready;
  for (std::size_t i = 0; i < nb; ++i) if (pending[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    std::size_t lowest = 0;  // the earliest in the study among the ready ones: a stable order
    for (std::size_t k = 1; k < ready.size(); ++k) if (ready[k] < ready[lowest]) lowest = k;
    const std::size_t i = ready[lowest];
    ready.erase(ready.begin() + static_cast<long>(lowest));
    order.push_back(i);
    for (std::size_t u : users[i]) if (--pending[u] == 0) ready.push_back(u);
  }
  if (order.size() != nb) {
    std::string loop;
    for (std::size_t i = 0; i < nb; ++i) if (pending[i] > 0) loop += (loop.empty() ? "" : ", ") + compiled[i].name;
    throw InputError(where + ": algebraic loop through blocks " + loop +
                     ": each passes its input to its output at the same instant (gain, sum, saturation, ad, da, or D "
                     "!= 0); put a block without direct feedthrough (D = 0, e.g. a strictly proper transfer "
                     "function) in the loop");
  }
  return order;
}

std::vector<int> BlockDiagram::lay_out(const std::vector<Block>& compiled, const std::vector<std::size_t>& order) {
  const std::size_t nb = compiled.size();
  // Signal s of the study's order (inputs, then blocks as written) → its index in evaluation order.
  std::vector<int> renumbered(static_cast<std::size_t>(kNumInputSignals) + nb);
  for (int i = 0; i < kNumInputSignals; ++i) renumbered[static_cast<std::size_t>(i)] = i;
  for (std::size_t k = 0; k < nb; ++k) renumbered[static_cast<std::size_t>(kNumInputSignals) + order[k]] = kNumInputSignals + static_cast<int>(k);
  for (std::size_t k = 0; k < nb; ++k) {
    Block b = compiled[order[k]];
    for (int& s : b.in) s = renumbered[static_cast<std::size_t>(s)];
    if (b.kind == Kind::kContinuous) {
      b.state_at = num_continuous_;
      num_continuous_ += b.states;
    } else if (b.kind == Kind::kDiscrete || b.kind == Kind::kTustin1) {
      if (b.kind == Kind::kTustin1) b.states = 1;
      b.state_at = num_discrete_;
      b.held_at = num_discrete_ + b.states;
      num_discrete_ += b.states + 1;
    }
    blocks_.push_back(std::move(b));
  }
  return renumbered;
}

std::vector<std::string> BlockDiagram::order() const {
  std::vector<std::string> names;
  for (const auto& b : blocks_) names.push_back(b.name);
  return names;
}

namespace {

// Tolerances of the pole tests, relative to the pole's magnitude: eigenvalues of an exactly
// marginal system come out a few ulps off the axis or the circle.
constexpr double kPoleTolerance = 1e-9;

/// Re p ≥ 0 (within the tolerance): unstable or marginal (an undamped oscillator), except a pole
/// at 0 (an integrator, on purpose in a PI law).
bool continuous_pole_counts_unstable(std::complex<double> p) {
  if (std::abs(p) <= kPoleTolerance) return false;
  return p.real() >= -kPoleTolerance * (1.0 + std::abs(p));
}

/// |z| ≥ 1 (within the tolerance), except z = 1 (a discrete integrator).
bool discrete_pole_counts_unstable(std::complex<double> z) {
  if (std::abs(z - 1.0) <= kPoleTolerance) return false;
  return std::abs(z) >= 1.0 - kPoleTolerance;
}

}  // namespace

std::vector<std::string> BlockDiagram::unstable_poles() const {
  std::vector<std::string> out;
  for (const auto& b : blocks_) {
    if (b.kind == Kind::kTustin1) {
      const double z = -b.tustin.d1();  // y_k + d1 y_{k-1} = ...: the pole is -d1
      if (discrete_pole_counts_unstable({z, 0.0})) out.push_back(fmt::format("{}: z = {}", b.name, z));
      continue;
    }
    if ((b.kind != Kind::kContinuous && b.kind != Kind::kDiscrete) || b.states == 0) continue;
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(b.A, false);
    for (const auto& p : eig.eigenvalues()) {
      const bool unstable = b.kind == Kind::kContinuous ? continuous_pole_counts_unstable(p) : discrete_pole_counts_unstable(p);
      if (unstable) out.push_back(fmt::format("{}: {} = {}{:+}i", b.name, b.kind == Kind::kContinuous ? "s" : "z", p.real(), p.imag()));
    }
  }
  return out;
}

long long BlockDiagram::sample_period_ticks() const {
  long long period = 1;
  for (const auto& b : blocks_) {
    if (b.kind == Kind::kDiscrete || b.kind == Kind::kTustin1) period = std::lcm(period, b.period_ticks);
  }
  return period;
}

}  // namespace rths
