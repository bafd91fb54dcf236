// The exit statuses of swimcont and swimcont_mpi (their meanings: apps/command.hpp and
// docs/user-guide.md, "Exit status"). Apart from command.hpp so that the MPI launcher
// (apps/mpi/launcher.cpp), which links none of swimcont's libraries, uses the same numbers.
#pragma once

namespace swimcont::app {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitPluginError = 3;

}  // namespace swimcont::app
