#include "engine/mpi_ranks.h"

#include <cstdlib>
#include <cstring>
#include <vector>

#ifdef PERCH_HAVE_MPI
#include <mpi.h>
#endif

namespace perch {
namespace {

[[maybe_unused]] int EnvInt(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::atoi(value) : 0;
}

constexpr int kBlockTag = 71;

}  // namespace

bool McRanks::LaunchedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

#ifdef PERCH_HAVE_MPI

bool McRanks::Available() { return true; }

McRanks::McRanks(bool use_mpi) {
  if (!use_mpi || !LaunchedByMpiLauncher()) return;
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    error_ = "MPI_Init_thread failed";
    return;
  }
  initialised_ = true;
  if (provided < MPI_THREAD_FUNNELED) {
    error_ = "the MPI library does not provide MPI_THREAD_FUNNELED";
    return;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

McRanks::~McRanks() {
  if (initialised_) MPI_Finalize();
}

void McRanks::SendBlock(std::uint64_t first_sample, std::uint64_t samples, const std::string& rows) {
  std::vector<char> message(16 + rows.size());
  std::memcpy(message.data(), &first_sample, 8);
  std::memcpy(message.data() + 8, &samples, 8);
  std::memcpy(message.data() + 16, rows.data(), rows.size());
  if (message.size() > static_cast<std::size_t>(INT32_MAX)) Abort(3);  // 2 GiB per block: not reachable
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, kBlockTag, MPI_COMM_WORLD);
}

void McRanks::ReceiveBlock(int from_rank, std::uint64_t* first_sample, std::uint64_t* samples, std::string* rows) {
  MPI_Status status;
  MPI_Probe(from_rank, kBlockTag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::vector<char> message(static_cast<std::size_t>(size));
  MPI_Recv(message.data(), size, MPI_BYTE, from_rank, kBlockTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (size < 16) Abort(3);
  std::memcpy(first_sample, message.data(), 8);
  std::memcpy(samples, message.data() + 8, 8);
  rows->assign(message.data() + 16, message.size() - 16);
}

void McRanks::Broadcast(std::uint64_t* values, int count) {
  if (initialised_) MPI_Bcast(values, count, MPI_UINT64_T, 0, MPI_COMM_WORLD);
}

void McRanks::Abort(int exit_code) {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

#else  // no MPI in this build

bool McRanks::Available() { return false; }

McRanks::McRanks(bool use_mpi) {
  if (use_mpi && LaunchedByMpiLauncher() && (EnvInt("OMPI_COMM_WORLD_SIZE") > 1 || EnvInt("PMI_SIZE") > 1)) {
    error_ = "this perch was built without MPI (PERCH_MPI=OFF) but was started as one of several MPI ranks";
  }
}
McRanks::~McRanks() = default;
void McRanks::SendBlock(std::uint64_t, std::uint64_t, const std::string&) { Abort(3); }
void McRanks::ReceiveBlock(int, std::uint64_t*, std::uint64_t*, std::string*) { Abort(3); }
void McRanks::Broadcast(std::uint64_t*, int) {}
void McRanks::Abort(int exit_code) { std::exit(exit_code); }

#endif

}  // namespace perch
