// Writing a controller plug-in: include this header, implement a Controller (see
// rths/control/controller.hpp for the timing contract), and register it once:
//
//     #include <rths/plugin.hpp>
//     class MyController final : public rths::Controller {
//      public:
//       MyController(const rths::ControllerContext& ctx, const rths::ControllerParameters& p)
//           : gain_(p.number("gain", 1.0, rths::ParameterBounds::non_negative())) { (void)ctx; }
//       std::string name() const override { return "my-controller"; }
//       double evaluate(const rths::ControllerInputs& in, std::span<const double>,
//                       std::span<const double>, std::span<double>) const override {
//         return gain_ * in.x_d_m;
//       }
//      private:
//       double gain_;
//     };
//     RTHS_CONTROLLER_PLUGIN(MyController)
//
// Build it as a shared library linked to rths::rths (find_package(rths)), then name it in a
// study: [controllers.MINE] plugin = "path/to/libmine.so", gain = 0.9. To run in the batched
// kernel, derive the class from rths::BatchedController too (rths/control/batched_controller.hpp).
#pragma once

#include <cstddef>
#include <cstring>
#include <exception>

#include <type_traits>

#include "rths/control/batched_controller.hpp"
#include "rths/control/controller.hpp"
#include "rths/control/controller_parameters.hpp"
#include "rths/version.hpp"

/// Bumped whenever Controller, ControllerInputs, ControllerContext or ControllerParameters change
/// in a way that breaks compiled plug-ins. rths refuses plug-ins built for another value.
#define RTHS_PLUGIN_ABI_VERSION 1

extern "C" {
/// Entry symbols a plug-in exports (RTHS_CONTROLLER_PLUGIN defines them).
using rths_plugin_abi_version_fn = int (*)();
using rths_plugin_create_fn = rths::Controller* (*)(const rths::ControllerContext*, const rths::ControllerParameters*,
                                                    char* error, std::size_t error_size);
using rths_plugin_destroy_fn = void (*)(rths::Controller*);
/// Optional (rths 0.2): the batched form of a controller the plug-in created, or null.
using rths_plugin_batched_fn = const rths::BatchedController* (*)(const rths::Controller*);
/// Optional (rths 0.2): the layout of the lanes the batched form was compiled for,
/// rths::batched_layout(); rths uses the batched form only when it matches its own.
using rths_plugin_batched_layout_fn = long (*)();
}

namespace rths {
/// kBatchLanes · 1000 + the lanes' alignment in bytes: what a batched plug-in and rths must agree on.
constexpr long batched_layout() { return static_cast<long>(kBatchLanes * 1000 + alignof(BatchLanes)); }
}  // namespace rths

namespace rths::plugin_detail {
/// CLASS's batched form when it derives from BatchedController, else null.
template <class C>
const BatchedController* batched_form_of(const Controller* c) {
  if constexpr (std::is_base_of_v<BatchedController, C>) {
    return static_cast<const C*>(c);
  } else {
    (void)c;
    return nullptr;
  }
}
}  // namespace rths::plugin_detail

/// Defines the entry symbols for CLASS, whose constructor takes
/// (const rths::ControllerContext&, const rths::ControllerParameters&). Exceptions thrown by the
/// constructor come back to rths as a message.
#define RTHS_CONTROLLER_PLUGIN(CLASS)                                                              \
  extern "C" __attribute__((visibility("default"))) int rths_plugin_abi_version() {                \
    return RTHS_PLUGIN_ABI_VERSION;                                                                \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) const char* rths_plugin_rths_version() {       \
    return rths::kVersion;                                                                         \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) rths::Controller* rths_plugin_create(          \
      const rths::ControllerContext* context, const rths::ControllerParameters* parameters,        \
      char* error, std::size_t error_size) {                                                       \
    try {                                                                                          \
      return new CLASS(*context, *parameters);                                                     \
    } catch (const std::exception& e) {                                                            \
      std::strncpy(error, e.what(), error_size - 1);                                               \
      error[error_size - 1] = '\0';                                                                \
    } catch (...) {                                                                                \
      std::strncpy(error, "unknown exception", error_size - 1);                                    \
      error[error_size - 1] = '\0';                                                                \
    }                                                                                              \
    return nullptr;                                                                                \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) void rths_plugin_destroy(rths::Controller* c) { \
    delete c;                                                                                      \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) const rths::BatchedController* rths_plugin_batched( \
      const rths::Controller* c) {                                                                 \
    return rths::plugin_detail::batched_form_of<CLASS>(c);                                         \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) long rths_plugin_batched_layout() {            \
    return rths::batched_layout();                                                                 \
  }
