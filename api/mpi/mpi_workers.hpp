// The sweep's cells over MPI ranks (api/sweep.hpp, RemoteWorkers): rank 0 hands out one cell at a
// time to whichever rank asks (dynamic load balancing: cells differ in cost by 10x and more) and
// collects the results; every other rank asks, runs the cell on its own Model and sends the result
// back. Built only when CMake finds MPI (into swimcont_mpi's module, apps/mpi/mpi_sweep.cpp).
//
// Messages (tag kToCoordinator, bytes): 'R' ready for a cell; 'D' + int64 cell + serialise(result)
// a finished cell (and ready for the next); 'F' + text: this rank could not set up (the file, the
// plugin) and takes no cell. Replies (tag kToWorker, bytes): int64 cell, or -1: stop, then the
// cell's warm start state (doubles, none: its own start). A rank asking while every cell left
// waits for a running predecessor (warm starts) is answered when one is ready.
#pragma once

#include "api/sweep.hpp"

#include <mpi.h>

#include <deque>
#include <string>
#include <vector>

namespace swimcont {

class MpiCoordinator : public RemoteWorkers {
 public:
  explicit MpiCoordinator(MPI_Comm comm);
  void poll(const std::function<Handout()>& next_cell, const std::function<void(long, CellResult)>& done) override;
  bool finished() const override;
  // After the sweep (or when rank 0 failed before it): every rank still waiting is told to stop;
  // a result that arrives now is dropped (the run that wanted it has ended).
  void stop_all();
  // What the ranks that could not set up said (rank, message).
  const std::vector<std::pair<int, std::string>>& setup_failures() const { return setup_failures_; }

 private:
  void reply(int rank, const Handout& handout);
  // Answers rank's ask, or queues it for a later poll (a wait).
  void serve(int rank, const std::function<Handout()>& next_cell);
  MPI_Comm comm_;
  int size_ = 1;
  std::vector<bool> stopped_;  // per rank: told to stop, or failed its setup
  std::vector<std::pair<int, std::string>> setup_failures_;
  std::deque<int> asking_;  // ranks waiting for a cell, in the order they asked
};

// Rank > 0: asks for cells and runs them until told to stop.
void mpi_serve_cells(MPI_Comm comm, const std::function<CellResult(const CellTask&)>& run_one);
// Rank > 0 whose setup failed: tells rank 0 why.
void mpi_report_setup_failure(MPI_Comm comm, const std::string& why);

}  // namespace swimcont
