// The two things the command line does with other programs, each written once: where this
// swimcont binary is (/proc/self/exe: `plot` finds its script and `reproduce` its examples
// relative to it, and `reproduce` runs it again), and running a program without a shell.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace swimcont::app {

// This binary's path, as the kernel resolves it; empty when it cannot be read.
std::filesystem::path this_executable();

// How a child ended.
struct ChildResult {
  bool started = false;  // false: it could not be started (errno in spawn_error)
  int spawn_error = 0;
  int exit_status = 0;   // its exit status, or 128 + the signal that ended it
};

// Runs argv (argv[0] looked up on PATH when it has no '/') without a shell and waits for it,
// through EINTR; with `log`, its stdout and stderr are appended to that file.
ChildResult run_child(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log = {});

}  // namespace swimcont::app
