// Signals during a run (docs/reliability.md, "Signals").
//   - SIGINT, SIGTERM and SIGHUP (a closed terminal) are one request: the first only sets a
//     flag, which the run polls between steps (an integrator step, a continuation step, an
//     optimiser iteration), so it can finish that step, write what it has and mark its manifest
//     "interrupted".
//   - A second of any of the three aborts at once: the handler writes the manifest prepared for
//     that moment (status "interrupted", message "aborted by a second signal") with
//     async-signal-safe calls only (open, write, fsync, rename) and ends the process with
//     128 + signal. Every file finished before is already in place (atomic writes).
//   - SIGPIPE is ignored: a closed stdout/stderr pipe turns into a write error the run reports,
//     not a silent death with the manifest "running".
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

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
int interrupt_signal();        // the signal received (SIGINT, SIGTERM, SIGHUP) or 0
void clear_interrupt();

// Conventional exit status of a run stopped by a signal: 128 + the signal number.
int interrupted_exit_status();

// What the handler writes to `target` when a second signal aborts the run: the manifest text
// as it should read then. Replaced whenever the manifest is written; cleared by an empty target.
void set_abort_record(const std::filesystem::path& target, const std::string& text);
void clear_abort_record();

}  // namespace swimcont::app
