// Records what a built-in controller sees and says over the first kRecordedTicks of one El Centro run
// (nominal plant, intensity 0.4, sensor noise on; the record's strong motion is within it), for the
// Octave transcriptions of tests/octave/ to replay: every call of
// the timing contract (controller.hpp) as a row of 7 doubles, [kind, t, x_d, v_d, a_d, x_m, y]
// with kind 0 for update_discrete (y = 0) and 1 for an RK4 stage's evaluate (y = its y_gc), then
// the run's logged controller signals, tick-major. Files (raw little-endian doubles):
//   PREFIX.calls    the calls, in order
//   PREFIX.signals  per tick, the controller's signals (signal_info order)
//   PREFIX.sizes    text: calls, ticks, signals
//
//   rths_controller_trace TYPE CASE PREFIX
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "rths/control/controller_factory.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/model/structure_case.hpp"
#include "rths/simulation/simulation.hpp"

namespace {

using namespace rths;

/// The part of the run recorded, ticks of 1/4096 s: the first 10 s, the strong motion of El
/// Centro (its peaks are between 2 and 6 s) and the adaptation's response to it, a quarter of the
/// record (the whole one made the Octave replay a minute of CI for ASMC).
constexpr int kRecordedTicks = 40960;

/// Forwards to `inner` and records each call's inputs and output.
class Recorder final : public Controller {
 public:
  explicit Recorder(std::shared_ptr<const Controller> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  int num_continuous_states() const override { return inner_->num_continuous_states(); }
  int num_discrete_states() const override { return inner_->num_discrete_states(); }
  void initialize(std::span<double> xc, std::span<double> xd) const override { inner_->initialize(xc, xd); }
  void update_discrete(const ControllerInputs& in, std::span<const double> xc, std::span<double> xd) const override {
    ++tick_;  // the timing contract: one discrete update a tick, before its RK4 stages
    add(0.0, in, 0.0);
    inner_->update_discrete(in, xc, xd);
  }
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override {
    const double y = inner_->evaluate(in, xc, xd, dxc);
    add(1.0, in, y);
    return y;
  }
  std::vector<SignalInfo> signal_info() const override { return inner_->signal_info(); }
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override {
    inner_->signals(in, xc, xd, out);
  }
  int tracking_estimate_signal() const override { return inner_->tracking_estimate_signal(); }
  const std::vector<double>& calls() const { return calls_; }

 private:
  void add(double kind, const ControllerInputs& in, double y) const {
    if (tick_ > kRecordedTicks) return;
    calls_.insert(calls_.end(), {kind, in.t_s, in.x_d_m, in.v_d_mps, in.a_d_mps2, in.x_m_m, y});
  }
  std::shared_ptr<const Controller> inner_;
  mutable std::vector<double> calls_;
  mutable int tick_ = 0;  // ticks begun
};

void write(const std::string& path, const std::vector<double>& v) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s TYPE CASE PREFIX\n", argv[0]);
    return 2;
  }
  try {
    ControllerSpec spec;
    spec.type = argv[1];
    const auto controller = make_controller(spec, ControllerContext{});
    const Recorder recorder(controller);
    const Scenario scenario =
        Scenario::make(StructureCase::from_name_or_file(argv[2]), GroundMotion::benchmark("el-centro"), 0.4);
    SimulationOptions options;
    options.record_history = true;
    const SimulationResult r = simulate(scenario, PlantParameters{}, recorder, options);
    if (r.status != RunStatus::kOk) throw std::runtime_error("the run ended " + std::string(to_string(r.status)));
    const TimeHistory& h = *r.history;
    const std::size_t ticks = std::min<std::size_t>(h.t_s.size(), kRecordedTicks);
    const std::size_t n = h.signals.size();
    std::vector<double> signals(ticks * n);
    for (std::size_t k = 0; k < ticks; ++k) {
      for (std::size_t j = 0; j < n; ++j) signals[k * n + j] = h.signals[j][k];
    }
    const std::string prefix = argv[3];
    write(prefix + ".calls", recorder.calls());
    write(prefix + ".signals", signals);
    std::ofstream(prefix + ".sizes") << recorder.calls().size() / 7 << " " << ticks << " " << n << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rths_controller_trace: %s\n", e.what());
    return 1;
  }
}
