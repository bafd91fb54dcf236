// The MPI module of swimcont_mpi (swimcont_mpi_sweep.so, started by apps/mpi/launcher.cpp):
// swimcont with the MPI code path of `swimcont sweep` (apps/sweep_command.hpp). Apart from the
// ordinary swimcont, so that it never depends on an MPI library (it runs where none is installed,
// and its other commands never meet MPI_Init's side effects); a module rather than the executable,
// so that a missing Open MPI runtime is reported by the launcher instead of the dynamic loader.
// With one rank it is swimcont; under `mpirun -n R` (R > 1) only `sweep` runs: rank 0 writes the
// output and hands out the cells, the other ranks run them (api/mpi/mpi_workers.hpp).
#include "api/mpi/mpi_workers.hpp"
#include "apps/command.hpp"
#include "apps/mpi/mpi_module.hpp"
#include "apps/sweep_command.hpp"

#include <mpi.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

int swimcont_mpi_main(int argc, char** argv) {
  int provided = 0;
  // Only the thread that runs the sweep calls MPI; the worker threads never do.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int status = 0;
  if (size == 1) {
    status = swimcont::app::swimcont_main(argc, argv);
  } else if (argc < 2 || std::strcmp(argv[1], "sweep") != 0) {
    if (rank == 0)
      std::fprintf(stderr, "error: under mpirun with %d ranks only `swimcont_mpi sweep CONFIG` runs; other commands "
                           "run with one process\n", size);
    status = swimcont::app::kExitUsage;
  } else {
    swimcont::app::SweepDistribution distribution;
    distribution.rank = rank;
    distribution.size = size;
    std::optional<swimcont::MpiCoordinator> coordinator;
    if (rank == 0) {
      coordinator.emplace(MPI_COMM_WORLD);
      distribution.coordinator = &*coordinator;
    } else if (!std::getenv("SWIMCONT_MPI_WORKER_LOG")) {
      // The other ranks read the same file: its mistakes are rank 0's to report, once.
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) ::dup2(null, STDERR_FILENO);
    }
    distribution.serve = [](const std::function<swimcont::CellResult(const swimcont::CellTask&)>& run_one) {
      swimcont::mpi_serve_cells(MPI_COMM_WORLD, run_one);
    };
    distribution.setup_failed = [](const std::string& why) { swimcont::mpi_report_setup_failure(MPI_COMM_WORLD, why); };
    swimcont::app::set_sweep_distribution(&distribution);
    status = swimcont::app::swimcont_main(argc, argv);
    if (rank == 0) {
      coordinator->stop_all();  // the ranks still waiting (rank 0 may have failed before the sweep)
      for (const auto& [r, why] : coordinator->setup_failures())
        std::fprintf(stderr, "warning: MPI rank %d took no cell: %s\n", r, why.c_str());
    } else {
      status = 0;  // a rank's failure is rank 0's to report (its exit status is the run's)
    }
    swimcont::app::set_sweep_distribution(nullptr);
  }
  MPI_Finalize();
  return status;
}
