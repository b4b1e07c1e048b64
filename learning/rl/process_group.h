#pragma once
/// @file
/// ProcessGroup: the processes that train one learner together, and how they split the work.

#include <string>
#include <vector>

namespace safedock::rl {

/// The processes (e.g. the MPI ranks of a job, or of one part of it) that run one
/// PPO training together. The learning layer sees only this interface: apps/ adapts
/// MPI to it, tests adapt threads. Every collective must be called by every process
/// of the group, in the same order.
class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  /// This process's index in the group, in [0, size()).
  virtual int rank() const = 0;
  /// The number of processes in the group (>= 1).
  virtual int size() const = 0;
  /// Every process's `bytes`, indexed by rank, on every process. Collective.
  virtual std::vector<std::string> AllGather(const std::string& bytes) const = 0;
  /// Whether this is rank 0 of the group: the one that writes the run's files and prints.
  bool is_root() const { return rank() == 0; }
};

/// A contiguous range [begin, end) of items.
struct IndexRange {
  int begin = 0;
  int end = 0;
  /// end - begin.
  int size() const { return end - begin; }
};

/// The contiguous share of `n` items that `rank` of `size` processes takes: ranks in
/// order cover [0, n), shares differ by at most one item (the first n % size ranks
/// take one more). Throws std::invalid_argument unless n >= 0 and 0 <= rank < size.
IndexRange ContiguousShare(int n, int rank, int size);

}  // namespace safedock::rl
