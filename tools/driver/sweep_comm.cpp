#include "driver/sweep_comm.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#ifdef THERMODEM_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only (Open MPI's and MPICH's deprecated C++ bindings not wanted)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace thermodem {

bool SweepComm::launched_by_mpi() {
  // Open MPI's mpirun, and PMIx/PMI launchers (MPICH's mpiexec, Slurm's srun).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef THERMODEM_HAVE_MPI

SweepComm::SweepComm() {
  if (!launched_by_mpi()) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized && MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

SweepComm::~SweepComm() {
  if (mpi_) MPI_Finalize();
}

void SweepComm::send(int to, SweepTag tag, const std::string& bytes) {
  if (!mpi_) throw std::logic_error("SweepComm::send without MPI");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, to, static_cast<int>(tag), MPI_COMM_WORLD);
}

bool SweepComm::poll(int& from, SweepTag& tag, std::string& bytes) {
  if (!mpi_) return false;
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::vector<char> buffer(static_cast<std::size_t>(count));
  MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  from = status.MPI_SOURCE;
  tag = static_cast<SweepTag>(status.MPI_TAG);
  bytes.assign(buffer.begin(), buffer.end());
  return true;
}

int SweepComm::broadcast(int value) {
  if (mpi_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

void SweepComm::abort(int code) {
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else  // built without MPI: a world of one

SweepComm::SweepComm() {
  int world = 1;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(v)) world = std::max(world, std::atoi(n));
  if (world > 1)  // every rank would run the whole sweep
    throw std::invalid_argument(
        "sweep: started by an MPI launcher, but this thermodem was built without MPI (THERMODEM_MPI=OFF); "
        "use --jobs N, or rebuild with Open MPI's libopenmpi-dev installed");
}
SweepComm::~SweepComm() = default;
void SweepComm::send(int, SweepTag, const std::string&) { throw std::logic_error("SweepComm::send without MPI"); }
bool SweepComm::poll(int&, SweepTag&, std::string&) { return false; }
int SweepComm::broadcast(int value) { return value; }
void SweepComm::abort(int code) { std::exit(code); }

#endif

}  // namespace thermodem
