#pragma once
/// @file
/// ShardedRolloutCollector: one iteration's samples collected by several processes, each over its share of the environments.

#include <cstdint>

#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {

class ProcessGroup;

/// Data-parallel collection ("distributed rollouts"): every process of `group` steps
/// a contiguous share of the run's environments with its own VectorRolloutCollector
/// (built with that share's first_environment), then all exchange their samples
/// (EncodeRollout, one AllGather per iteration) and every process returns the whole
/// rollout, merged as one collector over all environments would have produced it
/// (MergeRollouts). So with identical learners each process takes the same PPO
/// update, and the run equals a one-process run over the same environments bit for
/// bit. Collective: every process of the group calls Collect for every iteration.
class ShardedRolloutCollector final : public RolloutCollector {
 public:
  /// Over `local` (this process's share) and `group` (both must outlive the collector).
  ShardedRolloutCollector(VectorRolloutCollector& local, const ProcessGroup& group);
  void Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) override;

 private:
  VectorRolloutCollector& local_;
  const ProcessGroup& group_;
  Rollout share_;
};

}  // namespace safedock::rl
