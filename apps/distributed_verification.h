#pragma once
/// @file
/// MakeDistributedBatchRunner: `safedock verify`'s episodes spread over the ranks of a session.

#include <vector>

#include "mpi_session.h"
#include "safedock/diagrams/docking/docking_verification.h"

namespace safedock {
class ThreadPool;
}

namespace safedock::apps {

/// A VerificationBatchRunner over `session`: each rank runs its RankShare of a batch on
/// `pool` (RunVerificationBatch), then every rank gathers every rank's results
/// (EncodeEpisodeResults, MpiSession::AllGather) and returns all of them in the batch's
/// order, the same on every rank. With one process it is RunVerificationBatch on
/// `pool`. `session` and `pool` must outlive the runner. Collective: every rank must
/// call it with the same batch. For tests: if the environment variable
/// SAFEDOCK_TEST_FAIL_RANK names this rank, the runner throws before its first batch.
VerificationBatchRunner MakeDistributedBatchRunner(const MpiSession& session, ThreadPool& pool);

}  // namespace safedock::apps
