#pragma once
/// @file
/// MpiSession: the processes of one `safedock` run (MPI ranks, or one process).

#include <memory>
#include <string>
#include <vector>

#include "safedock/learning/rl/process_group.h"

namespace safedock::apps {

/// The processes that run one `safedock` command together. Built with MPI
/// (SAFEDOCK_WITH_MPI, apps/ only) and started by a launcher (mpirun, mpiexec, srun),
/// it owns MPI_Init and MPI_Finalize and its collectives span MPI_COMM_WORLD. Built
/// without MPI, or started without a launcher, it is rank 0 of 1, MPI is not
/// initialized and the collectives are the identity. MPI appears in
/// apps/mpi_session.cc only, never in a library header. One session per process,
/// created first thing in main().
class MpiSession {
 public:
  /// Initializes MPI (if built with it and started by a launcher). Without MPI, throws std::runtime_error when
  /// the launcher's environment says this process is one of several (a binary built
  /// without MPI under `mpirun -np 2` would otherwise run everything twice).
  MpiSession(int* argc, char*** argv);
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// Finalizes MPI (if it initialized it).
  ~MpiSession();

  /// Whether this build of safedock uses MPI.
  static bool built_with_mpi();
  /// This process's rank, in [0, size()).
  int rank() const { return rank_; }
  /// The number of processes.
  int size() const { return size_; }
  /// Whether this is rank 0, the one that prints progress and writes reports.
  bool is_root() const { return rank_ == 0; }

  /// Every rank's `bytes`, indexed by rank, on every rank (MPI_Allgatherv). Collective.
  /// Throws std::length_error if the total exceeds what an MPI count holds (2^31 - 1).
  std::vector<std::string> AllGather(const std::string& bytes) const;
  /// Rank `root`'s `bytes` on every rank (MPI_Bcast of the size, then the bytes). Collective.
  std::string Broadcast(const std::string& bytes, int root = 0) const;
  /// Waits until every rank is here. Collective.
  void Barrier() const;
  /// Ends every rank of the job with `code` (MPI_Abort; one process: std::exit). Does not return.
  [[noreturn]] void Abort(int code) const;

  /// Every rank as one rl::ProcessGroup (MPI_COMM_WORLD), e.g. for data-parallel
  /// training; valid while the session lives.
  std::unique_ptr<rl::ProcessGroup> WorldGroup() const;
  /// The ranks that pass the same `color` (>= 0) as one rl::ProcessGroup, ranked in
  /// world-rank order (MPI_Comm_split). Collective over all ranks.
  std::unique_ptr<rl::ProcessGroup> SplitGroup(int color) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialized_here_ = false;
};

/// The indices in [0, n) that `rank` of `size` processes works on: k with
/// k % size == rank, ascending (round robin: neighbouring items, e.g. a swept level's
/// episodes, spread over the ranks). Empty for a rank beyond n. Throws
/// std::invalid_argument unless 0 <= rank < size.
std::vector<int> RankShare(int n, int rank, int size);

}  // namespace safedock::apps
