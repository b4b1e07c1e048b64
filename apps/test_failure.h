#pragma once
/// @file
/// ThrowIfTestFailureRank: an injected failure on one rank, for the tests of a failing job.

#include "mpi_session.h"

namespace safedock::apps {

/// Throws std::runtime_error("injected failure ...") if the environment variable
/// SAFEDOCK_TEST_FAIL_RANK is set to this process's rank (tests only: they check that
/// a job with one failing rank ends instead of hanging in a collective). `where`
/// names the command in the message.
void ThrowIfTestFailureRank(const MpiSession& session, const char* where);

}  // namespace safedock::apps
