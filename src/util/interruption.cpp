#include "util/interruption.hpp"

#include <atomic>
#include <csignal>

namespace rths::interruption {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler stores to it");

extern "C" void on_signal(int signal) {
  int none = 0;
  if (!g_signal.compare_exchange_strong(none, signal)) {
    // A second signal: give up waiting for the commit in progress.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

void install_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // blocking reads and writes go on; the work polls requested()
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void request(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
}

void clear() { g_signal.store(0); }

bool requested() { return g_signal.load(std::memory_order_relaxed) != 0; }

int signal_number() { return g_signal.load(std::memory_order_relaxed); }

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace rths::interruption
