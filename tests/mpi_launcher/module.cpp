// A stand-in for the MPI module (apps/mpi/mpi_module.hpp) for tests/mpi_launcher_test.cpp: the
// same entry point, needing one library of its own (dependency.cpp) as the real module needs
// Open MPI's. It prints its arguments and returns that library's status.
#include "apps/mpi/mpi_module.hpp"

#include <cstdio>

extern "C" int swimcont_test_mpi_dependency_status();

int swimcont_mpi_main(int argc, char** argv) {
  std::printf("test module:");
  for (int i = 1; i < argc; ++i) std::printf(" %s", argv[i]);
  std::printf("\n");
  return swimcont_test_mpi_dependency_status();
}
