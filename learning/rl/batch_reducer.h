#pragma once
/// @file
/// BatchReducer: where a PPO update shared by several processes averages across them.

#include <Eigen/Core>

namespace safedock::rl {

/// Averages vectors element-wise across the processes (e.g. MPI ranks) that run one
/// PPO update together, each on its own equally sized share of the train batch.
/// PpoUpdater calls it, in the same order on every process, for: the advantage
/// statistics (mean, mean square), each minibatch's policy and value gradients
/// before the Adam steps, and the final KL. With identical initial networks and
/// optimisers every process then takes identical steps. A single process needs no
/// reducer (PpoUpdater's default: none).
class BatchReducer {
 public:
  virtual ~BatchReducer() = default;
  /// Replaces `values` by their mean over all processes (collective: every process
  /// calls it with a vector of the same size).
  virtual void Average(Eigen::Ref<Eigen::VectorXd> values) const = 0;
};

}  // namespace safedock::rl
