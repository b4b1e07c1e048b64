#pragma once
/// @file
/// Injected failures on one rank, for the tests of a failing job.

#include <memory>

#include "mpi_session.h"
#include "safedock/learning/rl/process_group.h"

namespace safedock::apps {

/// Throws std::runtime_error("injected failure ...") if the environment variable
/// SAFEDOCK_TEST_FAIL_RANK is set to this process's rank and SAFEDOCK_TEST_FAIL_EXCHANGE
/// is not set (tests only: they check that a job with one failing rank ends instead
/// of hanging in a collective). `where` names the command in the message.
void ThrowIfTestFailureRank(const MpiSession& session, const char* where);

/// `group` itself, or, if SAFEDOCK_TEST_FAIL_RANK names this process's rank and
/// SAFEDOCK_TEST_FAIL_EXCHANGE = n (>= 1), a group that throws the injected failure
/// at its n-th AllGather instead of taking part (tests only: a rank that fails in the
/// middle of a run, while the others wait for it in the exchange).
std::unique_ptr<rl::ProcessGroup> WithTestFailure(const MpiSession& session, std::unique_ptr<rl::ProcessGroup> group);

}  // namespace safedock::apps
