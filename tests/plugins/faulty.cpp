// A plug-in that misbehaves on request, for the containment tests. Parameters:
//   mode = "throw" (evaluate throws after t_fail_s), "nan" (returns NaN after t_fail_s),
//          "alloc" (evaluate throws std::bad_alloc after t_fail_s),
//          "constructor" (the constructor throws), "good" (tracks the target, y_gc = x_d).
#include <cmath>
#include <rths/plugin.hpp>
#include <new>
#include <stdexcept>

class FaultyController final : public rths::Controller {
 public:
  FaultyController(const rths::ControllerContext&, const rths::ControllerParameters& p)
      : mode_(p.text("mode", "good", {"good", "throw", "nan", "alloc", "constructor"})), t_fail_s_(p.number("t_fail_s", 0.5)) {
    if (mode_ == "constructor") throw std::runtime_error("refusing to build (mode = constructor)");
  }
  std::string name() const override { return "faulty"; }
  double evaluate(const rths::ControllerInputs& in, std::span<const double>, std::span<const double>,
                  std::span<double>) const override {
    if (in.t_s > t_fail_s_ && mode_ == "throw") throw std::runtime_error("faulty plug-in failed on purpose");
    if (in.t_s > t_fail_s_ && mode_ == "nan") return std::nan("");
    if (in.t_s > t_fail_s_ && mode_ == "alloc") throw std::bad_alloc();
    return in.x_d_m;
  }

 private:
  std::string mode_;
  double t_fail_s_;
};

RTHS_CONTROLLER_PLUGIN(FaultyController)
