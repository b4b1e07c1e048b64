#include "distributed_verification.h"

#include <stdexcept>
#include <string>

#include "safedock/diagrams/docking/episode_result_bytes.h"
#include "test_failure.h"
#include "safedock/common/thread_pool.h"

namespace safedock::apps {

VerificationBatchRunner MakeDistributedBatchRunner(const MpiSession& session, ThreadPool& pool) {
  return [&session, &pool](const std::vector<VerificationEpisode>& batch) {
    ThrowIfTestFailureRank(session, "verify");
    const int n = static_cast<int>(batch.size());
    if (session.size() == 1) return RunVerificationBatch(batch, pool);
    std::vector<VerificationEpisode> mine;
    for (const int k : RankShare(n, session.rank(), session.size())) mine.push_back(batch[static_cast<std::size_t>(k)]);
    const std::vector<std::string> gathered = session.AllGather(EncodeEpisodeResults(RunVerificationBatch(mine, pool)));
    std::vector<DockingEpisodeResult> results(batch.size());
    for (int r = 0; r < session.size(); ++r) {
      std::vector<DockingEpisodeResult> part = DecodeEpisodeResults(gathered[static_cast<std::size_t>(r)]);
      const std::vector<int> share = RankShare(n, r, session.size());
      if (part.size() != share.size()) {
        throw std::logic_error("distributed verify: rank " + std::to_string(r) + " returned " +
                               std::to_string(part.size()) + " results for " + std::to_string(share.size()) +
                               " episodes");
      }
      for (std::size_t i = 0; i < share.size(); ++i) results[static_cast<std::size_t>(share[i])] = std::move(part[i]);
    }
    return results;
  };
}

}  // namespace safedock::apps
