// The skeleton every run follows (simulate, continue, optimise; docs/reliability.md):
//
//   prepare_run (validated file, model, output folder checked but not created)
//     -> RunSession: the folder created and locked, the first manifest ("running"), the
//        interrupt guard (apps/interrupt.hpp)
//     -> session.run(body): the command's work, which returns its outcome
//     -> the final manifest (status and reason) -> the exit status.
//
// Whatever ends the work, the manifest ends saying how: an exception from the body (a model
// error, a full disk) is recorded as "failed" with its message before it reaches run_command,
// which prints it and exits 1; a second signal writes "interrupted" from the handler.
#pragma once

#include "apps/command.hpp"
#include "apps/interrupt.hpp"
#include "apps/run_output.hpp"

#include <functional>
#include <string>

namespace swimcont::app {

// How the command's work ended.
struct RunOutcome {
  RunStatus status = RunStatus::completed;
  std::string message;  // why, for interrupted and failed
};

class RunSession {
 public:
  // A new run of `command` in run.output (after check_output_folder): the manifest records the input.
  RunSession(const std::string& command, const PreparedRun& run, const CommandLine& line);
  // An earlier run continued in its reopened folder (`continue --resume`).
  RunSession(OutputFolder folder, RunManifest manifest);
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  OutputFolder& folder() { return folder_; }
  RunManifest& manifest() { return manifest_; }
  // Rewrites the manifest as it stands (still running): after each saved piece of work.
  void checkpoint() { manifest_.write(folder_); }

  // Runs the command's work and finishes the run with its outcome; returns the exit status
  // (0 completed, 1 failed, 128 + signal interrupted). An exception from body finishes the
  // run as failed with its message and is rethrown.
  int run(const std::function<RunOutcome()>& body);

 private:
  int finish(const RunOutcome& outcome);

  InterruptGuard interrupt_guard_;
  OutputFolder folder_;
  RunManifest manifest_;
};

// The exit status of an outcome (apps/command.hpp lists them).
int exit_status(RunStatus status);

}  // namespace swimcont::app
