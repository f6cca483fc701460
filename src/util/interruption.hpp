// Interruption by SIGINT (Ctrl-C) or SIGTERM (a scheduler's signal at a job's time limit): a
// long command installs the handlers, polls requested() between units of work, finishes the unit
// in progress (a journal commit) and says how to resume, instead of dying without a word.
// The handler only records the signal (async-signal-safe); nothing else happens in it.
#pragma once

namespace rths::interruption {

/// Installs handlers for SIGINT and SIGTERM that record the signal. A second signal of the same
/// kind while the first is being handled ends the process at once (the default action), so a
/// user who presses Ctrl-C twice is never ignored.
void install_handlers();

/// Records `signal` as if it had arrived: for a host that keeps its own handlers (the Python
/// module, whose interpreter owns SIGINT) and passes the interruption on.
void request(int signal);

/// Forgets a recorded signal, so that the next long command runs (the Python module, after it
/// raised KeyboardInterrupt).
void clear();

/// True once SIGINT or SIGTERM arrived after install_handlers() (or request()).
bool requested();

/// The signal that arrived (SIGINT or SIGTERM), 0 if none.
int signal_number();

/// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int signal);

}  // namespace rths::interruption
