#include "safedock/learning/rl/sharded_rollout_collector.h"

#include <string>
#include <vector>

#include "safedock/learning/rl/process_group.h"
#include "safedock/learning/rl/rollout_bytes.h"

namespace safedock::rl {

ShardedRolloutCollector::ShardedRolloutCollector(VectorRolloutCollector& local, const ProcessGroup& group)
    : local_(local), group_(group) {}

void ShardedRolloutCollector::Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) {
  local_.Collect(model, iteration, &share_);
  const std::vector<std::string> bytes = group_.AllGather(EncodeRollout(share_));
  std::vector<Rollout> parts;
  parts.reserve(bytes.size());
  for (const std::string& b : bytes) parts.push_back(DecodeRollout(b));
  MergeRollouts(parts, rollout);
}

}  // namespace safedock::rl
