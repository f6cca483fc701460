#include "util/test_hooks.hpp"

#include "util/interruption.hpp"

#include <time.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace rths::test_hooks {
namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

const char* hold_env() {
  static const char* v = env("RTHS_TEST_HOLD");
  return v;
}

const char* fault_env() {
  static const char* v = env("RTHS_TEST_FAULT");
  return v;
}

}  // namespace

bool active() { return hold_env() || fault_env(); }

void hold_point(std::string_view point) {
  const char* want = hold_env();
  if (!want || point != want) return;
  if (const char* notify = env("RTHS_TEST_HOLD_NOTIFY")) {
    std::ofstream(notify) << ::getpid() << ' ' << point << '\n';
  }
  // Until a signal ends the process, or SIGINT/SIGTERM asks the command to stop (it then
  // finishes the work in progress: the interruption tests aim their signal this way). The flag
  // is polled: the signal may be handled on any of the process's threads, not this one.
  while (!interruption::requested()) {
    const timespec nap{0, 10'000'000};  // 10 ms
    ::nanosleep(&nap, nullptr);
  }
}

void fault_point(std::string_view point) {
  const char* want = fault_env();
  if (want && point == want) throw std::runtime_error("test fault at " + std::string(point));
}

void kernel_fault_point() {
  const char* want = fault_env();
  if (want && std::string_view(want) == "kernel-logic-error") throw std::logic_error("test fault: a kernel defect");
}

}  // namespace rths::test_hooks
