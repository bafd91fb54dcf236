#include "apps/run_session.hpp"

#include <spdlog/spdlog.h>

namespace swimcont::app {

RunSession::RunSession(const std::string& command, const PreparedRun& run, const CommandLine& line)
    : folder_(run.output, line.force), manifest_(command, line.arguments) {
  clear_interrupt();
  manifest_.data().update(describe_input(run));
  manifest_.write(folder_);
}

RunSession::RunSession(OutputFolder folder, RunManifest manifest)
    : folder_(std::move(folder)), manifest_(std::move(manifest)) {
  clear_interrupt();
  manifest_.write(folder_);
}

int exit_status(RunStatus status) {
  switch (status) {
    case RunStatus::completed: return kExitSuccess;
    case RunStatus::interrupted: return interrupted_exit_status();
    case RunStatus::running:  // a run that ends cannot still be running
    case RunStatus::failed: return kExitFailure;
  }
  return kExitFailure;
}

int RunSession::run(const std::function<RunOutcome()>& body) {
  RunOutcome outcome;
  try {
    outcome = body();
  } catch (const std::exception& e) {
    finish({RunStatus::failed, e.what()});
    throw;
  }
  return finish(outcome);
}

int RunSession::finish(const RunOutcome& outcome) {
  RunOutcome final = outcome;
  if (final.status == RunStatus::running) final = {RunStatus::failed, "the run ended without an outcome"};
  manifest_.set_status(final.status, final.message);
  if (!manifest_.write_final(folder_)) {
    spdlog::error("the manifest of {} could not be written: it may still say \"running\"", folder_.path().string());
    return kExitFailure;
  }
  return exit_status(final.status);
}

}  // namespace swimcont::app
