// Linear blocks wired by named signals, like a small Simulink diagram: the description a study
// gives (`type = "blocks"`, docs/study-format.md) and the checked, compiled diagram that the
// blocks controller (blocks_controller.hpp) evaluates.
//
// Signals: the controller's inputs x_d (m), v_d (m/s), a_d (m/s²), x_m (m), f_m (N) of
// controller.hpp, and every block's output, named after the block. Block types:
//   gain               y = k·u
//   sum                y = ±u1 ± u2 ...   (inputs = ["lead", "-x_m"])
//   saturation         y = min(max(u, lower), upper)
//   ad, da             the benchmark's converters (docs/model.md §5; converters.hpp)
//   transfer-function  num/den in descending powers of s (continuous; discretize = "tustin" for
//                      Tustin at the loop's step) or of z (discrete, sampled every ts)
//   state-space        A, B, C, D (inline a/b/c/d, or variables of a MATLAB file); continuous
//                      without ts, discrete with ts; several inputs, one output
// Continuous blocks' states are the controller's continuous states, integrated by the loop's
// RK4 and evaluated at every stage. Discrete blocks follow controller.hpp's timing contract:
// sampled at t_k when k is a multiple of ts/dt, output held until the next sample.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "rths/control/converters.hpp"
#include "rths/control/tustin_filter.hpp"

namespace rths {

/// One block as the study describes it. `where` is "FILE:LINE" for messages.
struct BlockSpec {
  std::string name;
  std::string type;                 ///< gain, sum, saturation, ad, da, transfer-function, state-space
  std::string where;
  std::vector<std::string> inputs;  ///< signal names; in a sum, a leading '-' subtracts
  double gain = 1.0;                ///< gain: k
  double lower = 0.0, upper = 0.0;  ///< saturation limits, the signal's units
  ConverterOptions converters;      ///< ad, da: range and resolution (m)
  std::string domain = "s";         ///< transfer-function: "s" or "z"
  std::vector<double> num, den;     ///< transfer-function coefficients, descending powers
  std::string discretize;           ///< "" or "tustin" (s-domain transfer functions)
  Eigen::MatrixXd a, b, c, d;       ///< state-space (after reading `file`, if any)
  std::string file;                 ///< state-space: the MATLAB file A, B, C, D came from (resolved)
  double ts_s = 0.0;                ///< sample time, s: 0 = continuous (state-space), loop step (z)
  bool has_ts = false;              ///< the study gave ts
};

/// The whole description: the blocks and which signal is the command y_gc.
struct BlockDiagramSpec {
  std::vector<BlockSpec> blocks;
  std::string output;  ///< the signal that is the command y_gc (m)
  std::string where;   ///< "FILE:LINE" of the controller entry
  /// How messages name the output's key and where it was given: the study reader sets
  /// "controllers.LABEL.output" and its FILE:LINE (empty: `where`).
  std::string output_key = "output";
  std::string output_where;
};

/// The compiled diagram: blocks in evaluation order, state layout, matrices.
class BlockDiagram {
 public:
  static constexpr int kNumInputSignals = 5;  ///< x_d, v_d, a_d, x_m, f_m
  static constexpr int kMaxBlocks = 64;
  static constexpr int kMaxStates = 32;  ///< per block

  /// Checks and compiles; InputError "FILE:LINE: block 'NAME': ..." for an unknown signal or
  /// type, an algebraic loop (a cycle of blocks with direct feedthrough), wrong matrix sizes,
  /// non-finite entries, an improper transfer function, or a ts that is not a multiple of dt.
  BlockDiagram(const BlockDiagramSpec& spec, double dt_s);

  int num_continuous_states() const { return num_continuous_; }
  int num_discrete_states() const { return num_discrete_; }
  int num_signals() const { return kNumInputSignals + static_cast<int>(blocks_.size()); }
  /// Block names in evaluation order (for messages and tests).
  std::vector<std::string> order() const;
  /// Eigenvalues of the blocks' dynamics that are unstable or marginal: continuous with Re ≥ 0
  /// (an undamped oscillator too; except poles at 0, integrators), discrete with |z| ≥ 1 (except
  /// z = 1, a discrete integrator); within a relative 1e-9; as "block: value" lines, empty when
  /// none.
  std::vector<std::string> unstable_poles() const;

  /// All signals at one evaluation, in `sig` (num_signals()): the inputs, then each block's
  /// output. kUpdate: step 1 of the timing contract at tick `tick` (discrete blocks sample and
  /// update xd; dxc unused); otherwise an RK4 stage (discrete outputs held, xd only read, dxc
  /// written). Generic over the lane type; the 1-lane and batched forms both run it.
  template <bool kUpdate, class L>
  void evaluate(const L* inputs, const L* xc, std::conditional_t<kUpdate, L*, const L*> xd, L* dxc, long long tick,
                L* sig) const;
  /// Index of the command signal.
  int output_signal() const { return output_; }
  /// The ticks after which every discrete block has sampled a whole number of times: the least
  /// common multiple of their periods (1 when each samples every tick, or there are none).
  long long sample_period_ticks() const;

 private:
  enum class Kind { kGain, kSum, kSaturation, kAd, kDa, kContinuous, kDiscrete, kTustin1 };
  struct Block {
    std::string name, where;
    Kind kind = Kind::kGain;
    std::vector<int> in;        ///< signal indices
    std::vector<bool> negate;   ///< sum: subtract this input
    double gain = 1.0, lower = 0.0, upper = 0.0;
    Converter converter;         ///< ad, da
    Eigen::MatrixXd A, B, C, D;  ///< state-space (continuous or discrete)
    TustinFilter tustin;         ///< kTustin1: a first-order s-domain transfer function by Tustin
    int states = 0;              ///< continuous or discrete states
    int state_at = 0;            ///< first state in xc (continuous) or xd (discrete)
    int held_at = 0;             ///< discrete: the held output in xd
    long long period_ticks = 1;  ///< discrete: sampled when tick % period == 0
    bool feedthrough = true;     ///< output depends on the inputs at the same instant
  };
  // The constructor's steps.
  using SignalIndex = std::map<std::string, int>;  ///< name → index in the study's order (inputs, then blocks)
  static SignalIndex signal_index(const BlockDiagramSpec& spec);
  static Block compile_block(const BlockSpec& s, const SignalIndex& signal, const std::string& known, double dt_s);
  static void compile_transfer_function(const BlockSpec& s, double dt_s, Block& b);
  static void compile_state_space(const BlockSpec& s, double dt_s, Block& b);
  /// Blocks in an order where each comes after those it passes through at the same instant;
  /// InputError naming the blocks of an algebraic loop.
  static std::vector<std::size_t> evaluation_order(const std::vector<Block>& compiled, const std::string& where);
  /// Fills blocks_ in `order` with their states laid out; returns the study-order → evaluation-
  /// order renumbering of signals.
  std::vector<int> lay_out(const std::vector<Block>& compiled, const std::vector<std::size_t>& order);

  std::vector<Block> blocks_;  ///< in evaluation order; block i's output is signal 5 + i
  int output_ = 0;
  int num_continuous_ = 0, num_discrete_ = 0;
};

template <bool kUpdate, class L>
void BlockDiagram::evaluate(const L* inputs, const L* xc, std::conditional_t<kUpdate, L*, const L*> xd, L* dxc,
                            long long tick, L* sig) const {
  for (int i = 0; i < kNumInputSignals; ++i) sig[i] = inputs[i];
  for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
    const Block& b = blocks_[bi];
    L& y = sig[kNumInputSignals + static_cast<int>(bi)];
    switch (b.kind) {
      case Kind::kGain: y = b.gain * sig[b.in[0]]; break;
      case Kind::kSum: {
        L acc = b.negate[0] ? -sig[b.in[0]] : sig[b.in[0]];
        for (std::size_t k = 1; k < b.in.size(); ++k) acc = b.negate[k] ? acc - sig[b.in[k]] : acc + sig[b.in[k]];
        y = acc;
        break;
      }
      case Kind::kSaturation: y = clamp_between(sig[b.in[0]], L(b.lower), L(b.upper)); break;
      case Kind::kAd: y = b.converter.analog_to_digital(sig[b.in[0]]); break;
      case Kind::kDa: y = b.converter.digital_to_analog(sig[b.in[0]]); break;
      case Kind::kTustin1:
        if constexpr (kUpdate) {
          if (tick % b.period_ticks == 0) xd[b.held_at] = b.tustin.step(sig[b.in[0]], xd[b.state_at]);
        }
        y = xd[b.held_at];
        break;
      case Kind::kDiscrete: {
        if constexpr (kUpdate) {
          if (tick % b.period_ticks == 0) {  // y_k = C x_k + D u_k; x advances below
            L out = L(0.0);
            for (int j = 0; j < b.states; ++j) out = out + b.C(0, j) * xd[b.state_at + j];
            for (std::size_t k = 0; k < b.in.size(); ++k) out = out + b.D(0, static_cast<long>(k)) * sig[b.in[k]];
            xd[b.held_at] = out;
          }
        }
        y = xd[b.held_at];
        break;
      }
      case Kind::kContinuous: {
        L out = L(0.0);
        for (int j = 0; j < b.states; ++j) out = out + b.C(0, j) * xc[b.state_at + j];
        for (std::size_t k = 0; k < b.in.size(); ++k) out = out + b.D(0, static_cast<long>(k)) * sig[b.in[k]];
        y = out;
        break;
      }
    }
  }
  // The states' change once every signal is known (a block without feedthrough may be
  // evaluated before its inputs): at an RK4 stage dx/dt = A x + B u of the continuous blocks;
  // at a tick x_{k+1} = A x_k + B u_k of the discrete blocks sampled now.
  if constexpr (!kUpdate) {
    for (const Block& b : blocks_) {
      if (b.kind != Kind::kContinuous) continue;
      for (int r = 0; r < b.states; ++r) {
        L v = L(0.0);
        for (int j = 0; j < b.states; ++j) v = v + b.A(r, j) * xc[b.state_at + j];
        for (std::size_t k = 0; k < b.in.size(); ++k) v = v + b.B(r, static_cast<long>(k)) * sig[b.in[k]];
        dxc[b.state_at + r] = v;
      }
    }
  } else {
    (void)dxc;
    for (const Block& b : blocks_) {
      if (b.kind != Kind::kDiscrete || tick % b.period_ticks != 0) continue;
      L next[kMaxStates];
      for (int r = 0; r < b.states; ++r) {
        L v = L(0.0);
        for (int j = 0; j < b.states; ++j) v = v + b.A(r, j) * xd[b.state_at + j];
        for (std::size_t k = 0; k < b.in.size(); ++k) v = v + b.B(r, static_cast<long>(k)) * sig[b.in[k]];
        next[r] = v;
      }
      for (int r = 0; r < b.states; ++r) xd[b.state_at + r] = next[r];
    }
  }
}

}  // namespace rths
