#pragma once
/// @file interrupt.hpp
/// @brief SIGINT and SIGTERM as a request to stop a run at the next step boundary.
///
/// A batch system ends a job with SIGTERM (and SIGKILL a while later); a user presses Ctrl-C.
/// Either way the run should stop where its state is consistent, write its summary with status
/// `interrupted` and leave a checkpoint, not vanish. The handler only records the signal; the
/// time loop polls it. A second signal of the same kind ends the process at once (the default
/// action), for a user who does not want to wait for the step to finish.

namespace pulvis::coupling {

/// Installs the handlers for SIGINT and SIGTERM (idempotent).
void catch_interrupts();

/// The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
[[nodiscard]] int interrupt_signal();

/// "SIGINT" or "SIGTERM" (or "signal N").
[[nodiscard]] const char* signal_name(int signal);

} // namespace pulvis::coupling
