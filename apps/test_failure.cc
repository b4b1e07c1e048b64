#include "test_failure.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace safedock::apps {

void ThrowIfTestFailureRank(const MpiSession& session, const char* where) {
  const char* value = std::getenv("SAFEDOCK_TEST_FAIL_RANK");
  if (value == nullptr || *value == '\0') return;
  if (std::to_string(session.rank()) == value) {
    throw std::runtime_error(std::string(where) + ": injected failure on rank " + value +
                             " (SAFEDOCK_TEST_FAIL_RANK, for tests)");
  }
}

}  // namespace safedock::apps
