// Clean stops: SIGINT and SIGTERM ask the run to stop after the current step; the runner
// then writes the last state as a frame, flushes, and exits with kExitStopped. A second
// signal ends the process at once (the handler is one-shot: SA_RESETHAND).
#pragma once

namespace pm {

// Blocks SIGINT and SIGTERM: the first thing the command line does, so a signal that arrives
// while the program starts (the wait-policy re-exec keeps the mask and the pending signal)
// waits for install_stop_handlers() or release_stop_signals() instead of killing the process.
void defer_stop_signals();
// Unblocks them with their default action (commands that do not stop cleanly).
void release_stop_signals();
// Installs the one-shot handlers for SIGINT and SIGTERM (idempotent), then unblocks them (a
// deferred signal is handled at once). The command line calls it; a library user (Python)
// may leave its own handlers in place and call request_stop().
void install_stop_handlers();
// True once a stop was requested (by a signal or request_stop()).
bool stop_requested();
// The signal that asked for the stop (0 if none, or if request_stop() did).
int stop_signal();
void request_stop();
// Throws pm::StoppedError (exit 7) if a stop was requested before the run began (nothing
// was written yet, so there is nothing to continue from).
void throw_if_stopped_before_start();
void clear_stop_request();

} // namespace pm
