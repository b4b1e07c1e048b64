#include "test_failure.h"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace safedock::apps {

namespace {

// Whether SAFEDOCK_TEST_FAIL_RANK names `rank`.
bool FailsHere(int rank) {
  const char* value = std::getenv("SAFEDOCK_TEST_FAIL_RANK");
  return value != nullptr && *value != '\0' && std::to_string(rank) == value;
}

// SAFEDOCK_TEST_FAIL_EXCHANGE as a positive number, 0 if unset.
long FailingExchange() {
  const char* value = std::getenv("SAFEDOCK_TEST_FAIL_EXCHANGE");
  if (value == nullptr || *value == '\0') return 0;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  if (*end != '\0' || n < 1) {
    throw std::invalid_argument(std::string("SAFEDOCK_TEST_FAIL_EXCHANGE=") + value + ": expected a count >= 1");
  }
  return n;
}

// A group whose n-th AllGather throws on this rank.
class FailingProcessGroup final : public rl::ProcessGroup {
 public:
  FailingProcessGroup(std::unique_ptr<rl::ProcessGroup> inner, int world_rank, long fail_at)
      : inner_(std::move(inner)), world_rank_(world_rank), fail_at_(fail_at) {}
  int rank() const override { return inner_->rank(); }
  int size() const override { return inner_->size(); }
  std::vector<std::string> AllGather(const std::string& bytes) const override {
    if (++calls_ == fail_at_) {
      throw std::runtime_error("injected failure on rank " + std::to_string(world_rank_) + " at exchange " +
                               std::to_string(calls_) + " (SAFEDOCK_TEST_FAIL_EXCHANGE, for tests)");
    }
    return inner_->AllGather(bytes);
  }

 private:
  std::unique_ptr<rl::ProcessGroup> inner_;
  int world_rank_;
  long fail_at_;
  mutable long calls_ = 0;
};

}  // namespace

void ThrowIfTestFailureRank(const MpiSession& session, const char* where) {
  if (!FailsHere(session.rank()) || FailingExchange() > 0) return;
  throw std::runtime_error(std::string(where) + ": injected failure on rank " + std::to_string(session.rank()) +
                           " (SAFEDOCK_TEST_FAIL_RANK, for tests)");
}

std::unique_ptr<rl::ProcessGroup> WithTestFailure(const MpiSession& session, std::unique_ptr<rl::ProcessGroup> group) {
  const long at = FailingExchange();
  if (!FailsHere(session.rank()) || at == 0) return group;
  return std::make_unique<FailingProcessGroup>(std::move(group), session.rank(), at);
}

}  // namespace safedock::apps
