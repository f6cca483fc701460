// A plug-in with a batched form (y_gc = x_d on every lane). Built twice: as it should be, and with
// RTHS_TEST_WRONG_LAYOUT, which claims another lane layout, as a plug-in built against an rths
// with other lanes would: rths must then run it one run at a time.
#include <rths/plugin.hpp>

class TargetFollower final : public rths::Controller, public rths::BatchedController {
 public:
  TargetFollower(const rths::ControllerContext&, const rths::ControllerParameters&) {}
  std::string name() const override { return "target-follower"; }
  double evaluate(const rths::ControllerInputs& in, std::span<const double>, std::span<const double>,
                  std::span<double>) const override {
    return in.x_d_m;
  }
  void evaluate(const rths::LaneInputs<rths::BatchLanes>& in, std::span<const rths::BatchLanes>,
                std::span<const rths::BatchLanes>, std::span<rths::BatchLanes>, rths::BatchLanes& y_gc_m) const override {
    y_gc_m = in.x_d_m;
  }
};

#ifndef RTHS_TEST_WRONG_LAYOUT
RTHS_CONTROLLER_PLUGIN(TargetFollower)
#else
extern "C" __attribute__((visibility("default"))) int rths_plugin_abi_version() { return RTHS_PLUGIN_ABI_VERSION; }
extern "C" __attribute__((visibility("default"))) rths::Controller* rths_plugin_create(
    const rths::ControllerContext* context, const rths::ControllerParameters* parameters, char*, std::size_t) {
  return new TargetFollower(*context, *parameters);
}
extern "C" __attribute__((visibility("default"))) void rths_plugin_destroy(rths::Controller* c) { delete c; }
extern "C" __attribute__((visibility("default"))) const rths::BatchedController* rths_plugin_batched(
    const rths::Controller* c) {
  return static_cast<const TargetFollower*>(c);
}
extern "C" __attribute__((visibility("default"))) long rths_plugin_batched_layout() { return rths::batched_layout() + 1; }
#endif
