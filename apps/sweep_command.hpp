// `swimcont sweep CONFIG [--jobs N] [--resume]`: many independent jobs from one YAML file, one
// per cell of a grid of outer parameter values (docs/user-guide.md, "swimcont sweep"). The file:
//   model: {...}                      the model, as for every command
//   sweep:                            the outer parameters and the inner job
//     job: continue                   simulate, orbit, continue or optimise
//     values: {A_1: [0.5, 1]}         value lists
//     linear: {omega: [0.5, 2, 4]}    [lower, upper, count], equally spaced
//     log: {k_1: [1e-3, 1, 4]}        [lower, upper, count], equally spaced in the logarithm
//     combine: grid                   every combination (first parameter slowest) or zip
//     max_cells: 10000                more cells need --force
//   continue: {...}                   the inner job's usual section (simulate, orbit, continue, optimise)
//   output: DIR
// Output folder:
//   cells.csv               one row per cell in cell order: cell, the outer values, status,
//                           failure, the job's summary measures (api/sweep.hpp, sweep_columns)
//   cells/<k>/summary.json  cell k: its parameters, status, failure and message, measures, time
//   manifest.json           as every run's, with the sweep's cells, outer values and progress
// The engine is the library's (api/sweep.hpp): worker threads with a Model each; built with MPI,
// `mpirun -n R swimcont_mpi sweep CONFIG` hands the cells to the ranks (api/mpi/mpi_workers.hpp).
#pragma once

#include "api/sweep.hpp"
#include "apps/command.hpp"
#include "apps/options.hpp"

#include <functional>
#include <memory>
#include <string>

namespace swimcont::app {

std::shared_ptr<const OptionTable> sweep_section_table();
std::shared_ptr<const OptionTable> sweep_config_table();
Command sweep_command();

// The MPI ranks of this process (set by the MPI executable's main before swimcont_main; absent:
// threads only). Rank 0 runs the sweep with `coordinator` as its remote workers; every other
// rank reads the same file and runs the cells it is handed (serve), writing nothing.
struct SweepDistribution {
  int rank = 0, size = 1;
  RemoteWorkers* coordinator = nullptr;  // rank 0
  // Rank > 0: asks rank 0 for cells and runs them with run_one until told to stop.
  std::function<void(const std::function<CellResult(const CellTask&)>& run_one)> serve;
  // Rank > 0 whose setup failed (the file, the plugin): rank 0 is told why and sends it no cell.
  std::function<void(const std::string& why)> setup_failed;
};
void set_sweep_distribution(SweepDistribution* distribution);

}  // namespace swimcont::app
