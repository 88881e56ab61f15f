#include "idem/core/interrupt.hpp"

#include <atomic>
#include <csignal>

#include "idem/core/error.hpp"

namespace idem {
namespace {
std::atomic<bool> g_requested{false};

extern "C" void on_signal(int sig) {
  g_requested.store(true);
  std::signal(sig, SIG_DFL);  // a second signal ends the process immediately
}
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupt_requested() { return g_requested.load(std::memory_order_relaxed); }

void check_interrupt() {
  if (g_requested.load(std::memory_order_relaxed)) throw Interrupted();
}

void set_interrupt_requested(bool value) { g_requested.store(value); }

}  // namespace idem
