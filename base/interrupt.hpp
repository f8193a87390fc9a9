#pragma once
/// @file interrupt.hpp
/// @brief SIGINT and SIGTERM as a request to stop a run at the next step boundary.
///
/// A batch system ends a job with SIGTERM (and SIGKILL a while later); a user presses Ctrl-C.
/// Either way the run should stop where its state is consistent, write its summary with status
/// `interrupted` and leave a checkpoint, not vanish. The handler only records the signal; the
/// time loop polls it. A second signal of the same kind ends the process at once (the default
/// action), for a user who does not want to wait for the step to finish.

#include "base/error.hpp"

#include <string>

namespace pulvis {

/// A run stopped by SIGINT or SIGTERM after writing its output; `pulvis` exits with 128 + the
/// signal's number, as a shell reports a process ended by that signal.
class Interrupted : public RunError {
public:
  Interrupted(int signal, const std::string& what) : RunError(what), signal_(signal) {}
  [[nodiscard]] int signal() const { return signal_; }

private:
  int signal_;
};

/// Installs the handlers for SIGINT and SIGTERM (idempotent).
void catch_interrupts();

/// The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
[[nodiscard]] int interrupt_signal();

/// "SIGINT" or "SIGTERM" (or "signal N").
[[nodiscard]] const char* signal_name(int signal);

} // namespace pulvis
