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

void MpiCoordinator::reply(int rank, long cell) {
  const int64_t value = cell;
  MPI_Send(&value, 1, MPI_INT64_T, rank, kToWorker, comm_);
  if (cell < 0) stopped_[static_cast<size_t>(rank)] = true;
}

void MpiCoordinator::poll(const std::function<std::optional<long>()>& next_cell,
                          const std::function<void(long, CellResult)>& done) {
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
    const std::optional<long> next = next_cell();
    reply(rank, next ? *next : -1);
  }
}

bool MpiCoordinator::finished() const {
  for (bool s : stopped_)
    if (!s) return false;
  return true;
}

void MpiCoordinator::stop_all() {
  while (!finished()) {
    poll([]() -> std::optional<long> { return std::nullopt; }, [](long, CellResult) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void mpi_serve_cells(MPI_Comm comm, const std::function<CellResult(long)>& run_one) {
  std::string message = "R";
  for (;;) {
    send_bytes(comm, message);
    int64_t cell = -1;
    MPI_Recv(&cell, 1, MPI_INT64_T, 0, kToWorker, comm, MPI_STATUS_IGNORE);
    if (cell < 0) return;
    const CellResult r = run_one(static_cast<long>(cell));
    message = "D";
    message.append(reinterpret_cast<const char*>(&cell), sizeof cell);
    message += serialise(r);
  }
}

void mpi_report_setup_failure(MPI_Comm comm, const std::string& why) { send_bytes(comm, "F" + why); }

}  // namespace swimcont
