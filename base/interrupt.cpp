/// @file interrupt.cpp
/// @brief Recording SIGINT and SIGTERM for a clean stop (interrupt.hpp).
#include "base/interrupt.hpp"

#include <csignal>

namespace pulvis {

namespace {
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_interrupt(int signal) {
  g_signal = signal;
  // The next signal of this kind takes its default action: a second Ctrl-C ends the process.
  std::signal(signal, SIG_DFL);
}
} // namespace

void catch_interrupts() {
  struct sigaction action = {};
  action.sa_handler       = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0; // no SA_RESTART: a blocking write returns and the loop sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_signal() {
  return int(g_signal);
}

const char* signal_name(int signal) {
  switch (signal) {
  case SIGINT:
    return "SIGINT";
  case SIGTERM:
    return "SIGTERM";
  default:
    return "a signal";
  }
}

} // namespace pulvis
