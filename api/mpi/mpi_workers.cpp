#include "api/mpi/mpi_workers.hpp"

#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>

namespace swimcont {

namespace {

constexpr int kToCoordinator = 71, kToWorker = 72;

std::string receive_bytes(MPI_Comm comm, const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string bytes(static_cast<size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, kToCoordinator, comm, MPI_STATUS_IGNORE);
  return bytes;
}

void send_bytes(MPI_Comm comm, const std::string& bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kToCoordinator, comm);
}

}  // namespace

MpiCoordinator::MpiCoordinator(MPI_Comm comm) : comm_(comm) {
  MPI_Comm_size(comm_, &size_);
  stopped_.assign(static_cast<size_t>(size_), false);
  stopped_[0] = true;  // rank 0 is this one
}

void MpiCoordinator::reply(int rank, const Handout& handout) {
  const bool run = handout.kind == Handout::Kind::run;
  const int64_t cell = run ? handout.task.cell : -1;
  std::string bytes(reinterpret_cast<const char*>(&cell), sizeof cell);
  if (run) bytes.append(reinterpret_cast<const char*>(handout.task.warm.data()), handout.task.warm.size() * sizeof(double));
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, rank, kToWorker, comm_);
  if (!run) stopped_[static_cast<size_t>(rank)] = true;
}

void MpiCoordinator::serve(int rank, const std::function<Handout()>& next_cell) {
  const Handout h = next_cell();
  if (h.kind == Handout::Kind::wait) asking_.push_back(rank);
  else reply(rank, h);
}

void MpiCoordinator::poll(const std::function<Handout()>& next_cell, const std::function<void(long, CellResult)>& done) {
  // The ranks that asked while no cell was ready, first (a finished cell may have readied one).
  for (size_t i = asking_.size(); i-- > 0;) {
    const int rank = asking_.front();
    asking_.pop_front();
    serve(rank, next_cell);
  }
  // Serve every message there is; a blocking receive would spin a core (Open MPI polls), so the
  // caller waits on its own threads between polls instead.
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kToCoordinator, comm_, &flag, &status);
    if (!flag) return;
    const std::string bytes = receive_bytes(comm_, status);
    const int rank = status.MPI_SOURCE;
    if (bytes.empty()) continue;
    if (bytes[0] == 'F') {
      setup_failures_.emplace_back(rank, bytes.substr(1));
      stopped_[static_cast<size_t>(rank)] = true;
      continue;
    }
    if (bytes[0] == 'D' && bytes.size() >= 1 + sizeof(int64_t)) {
      int64_t cell = 0;
      std::memcpy(&cell, bytes.data() + 1, sizeof cell);
      done(static_cast<long>(cell), deserialise_cell_result(bytes.substr(1 + sizeof cell)));
    }
    serve(rank, next_cell);
  }
}

bool MpiCoordinator::finished() const {
  if (!asking_.empty()) return false;
  for (bool s : stopped_)
    if (!s) return false;
  return true;
}

void MpiCoordinator::stop_all() {
  while (!finished()) {
    poll([] { return Handout{}; }, [](long, CellResult) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void mpi_serve_cells(MPI_Comm comm, const std::function<CellResult(const CellTask&)>& run_one) {
  std::string message = "R";
  for (;;) {
    send_bytes(comm, message);
    // Iprobe and sleep, not a blocking receive (Open MPI's spins a core): the answer may wait
    // for a predecessor running elsewhere (warm starts).
    MPI_Status probed;
    for (int flag = 0;;) {
      MPI_Iprobe(0, kToWorker, comm, &flag, &probed);
      if (flag) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    int count = 0;
    MPI_Get_count(&probed, MPI_BYTE, &count);
    std::string bytes(static_cast<size_t>(count), '\0');
    MPI_Recv(bytes.data(), count, MPI_BYTE, 0, kToWorker, comm, MPI_STATUS_IGNORE);
    int64_t cell = -1;
    if (bytes.size() < sizeof cell || (bytes.size() - sizeof cell) % sizeof(double) != 0) return;
    std::memcpy(&cell, bytes.data(), sizeof cell);
    if (cell < 0) return;
    CellTask task{static_cast<long>(cell), std::vector<double>((bytes.size() - sizeof cell) / sizeof(double))};
    std::memcpy(task.warm.data(), bytes.data() + sizeof cell, task.warm.size() * sizeof(double));
    const CellResult r = run_one(task);
    message.assign(1, 'D');  // not = "D": GCC 12's -Wrestrict false positive
    message.append(reinterpret_cast<const char*>(&cell), sizeof cell);
    message += serialise(r);
  }
}

void mpi_report_setup_failure(MPI_Comm comm, const std::string& why) {
  std::string message = "F";  // appended, not "F" + why: GCC 12's -Wrestrict false positive
  message += why;
  send_bytes(comm, message);
}

}  // namespace swimcont
