// The MPI side of `perch mc` under mpirun: which rank this process is, and the few messages the
// Monte Carlo run exchanges (finished blocks of record rows sent to rank 0, the start sample sent
// from rank 0). MPI is initialised only when an MPI launcher started the process (its environment
// variables are set): a plain `perch` never pays for MPI's singleton start-up (about 1 s with
// OpenMPI 4.1 here) and needs no MPI runtime at all. engine/mpi_ranks.cc is the only file that
// includes <mpi.h>; built without MPI (PERCH_MPI=OFF), every process is a single rank.
#pragma once

#include <cstdint>
#include <string>

namespace perch {

class McRanks {
 public:
  // True when OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE is set (mpirun, srun, mpiexec).
  static bool LaunchedByMpiLauncher();
  // Whether this binary was built with MPI.
  static bool Available();

  // Initialises MPI (thread level FUNNELED: only the calling thread talks MPI) when launched by an
  // MPI launcher; otherwise rank 0 of 1 without MPI. error() is non-empty when MPI was needed but
  // could not start, or the binary has no MPI and more than one rank was launched.
  // With use_mpi false: always rank 0 of 1, MPI untouched (for callers that run alone).
  explicit McRanks(bool use_mpi = true);
  ~McRanks();  // MPI_Finalize
  McRanks(const McRanks&) = delete;
  McRanks& operator=(const McRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool using_mpi() const { return initialised_; }
  const std::string& error() const { return error_; }

  // Blocks of record rows, in each sender's order (MPI keeps the order between two ranks).
  void SendBlock(std::uint64_t first_sample, std::uint64_t samples, const std::string& rows);
  void ReceiveBlock(int from_rank, std::uint64_t* first_sample, std::uint64_t* samples, std::string* rows);
  // values[0..count) from rank 0 to every rank.
  void Broadcast(std::uint64_t* values, int count);
  // Ends every rank with `exit_code` (after rank 0 failed and the others would wait for it forever).
  [[noreturn]] void Abort(int exit_code);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
  std::string error_;
};

}  // namespace perch
