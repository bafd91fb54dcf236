// SIGINT / SIGTERM handling for long runs: the first signal only sets a flag, which the run
// polls between steps (a simulated period, a continuation step), so it can finish that step,
// write what it has and mark its manifest as interrupted. The handler is installed with
// SA_RESETHAND: a second signal takes the default action and ends the process at once.
#pragma once

#include <atomic>

namespace swimcont::app {

// Installs the handlers for its lifetime (the previous handlers come back on destruction).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

bool interrupt_requested();
// The same request as a flag a computation can poll (ContinuationSettings::interrupt): set by
// the signal handler itself (a lock-free atomic store is async-signal-safe), cleared with the rest.
const std::atomic<bool>* interrupt_flag();
int interrupt_signal();        // the signal received (SIGINT, SIGTERM) or 0
void request_interrupt(int signal_number);  // as if the signal had arrived (tests, internal stops)
void clear_interrupt();

// Conventional exit status of a run stopped by a signal: 128 + the signal number.
int interrupted_exit_status();

}  // namespace swimcont::app
