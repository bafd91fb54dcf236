// The one entry point of the MPI module (apps/mpi/mpi_sweep.cpp, built as the shared module
// swimcont_mpi_sweep.so), which the launcher swimcont_mpi (apps/mpi/launcher.cpp) looks up by
// name after dlopen: a C function with main's signature, returning main's exit status.
#pragma once

extern "C" __attribute__((visibility("default"))) int swimcont_mpi_main(int argc, char** argv);

namespace swimcont::app {
using MpiEntryPoint = decltype(&swimcont_mpi_main);
inline constexpr const char* kMpiEntryPointName = "swimcont_mpi_main";  // the name just above
}  // namespace swimcont::app
