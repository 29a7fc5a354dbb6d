// The MPI face of `thermodem sweep`: rank 0 hands out runs and writes the tables, every rank
// runs runs. A process not started by an MPI launcher (or a build without MPI,
// THERMODEM_MPI=OFF) is a world of one and never touches MPI.
#pragma once

#include <string>

namespace thermodem {

// Message tags between the ranks of a sweep.
enum class SweepTag : int {
  ready = 1,   // worker -> 0: one of my run slots is free
  assign = 2,  // 0 -> worker: "index\nid" of a run to run
  stop = 3,    // 0 -> worker: nothing left to hand out; finish and return
  result = 4,  // worker -> 0: a finished run (JSON: record and summary text)
  abort = 5,   // 0 -> worker: the sweep was interrupted; stop your runs and exit
};

class SweepComm {
 public:
  SweepComm();   // MPI_Init when launched by mpirun/mpiexec (and built with MPI)
  ~SweepComm();  // MPI_Finalize
  SweepComm(const SweepComm&) = delete;
  SweepComm& operator=(const SweepComm&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool parallel() const { return size_ > 1; }

  void send(int to, SweepTag tag, const std::string& bytes);
  // Receives one waiting message, if any (never blocks).
  bool poll(int& from, SweepTag& tag, std::string& bytes);
  // Rank 0's `value` on every rank.
  int broadcast(int value);
  // Ends every rank of the job (an error on one rank that the others cannot recover from).
  [[noreturn]] void abort(int code);

  // True when the environment says an MPI launcher started this process.
  static bool launched_by_mpi();

 private:
  bool mpi_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace thermodem
