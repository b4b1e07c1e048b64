#pragma once
/// @file
/// ThreadProcessGroup: the processes of an rl::ProcessGroup played by threads, for tests.

#include <barrier>
#include <memory>
#include <string>
#include <vector>

#include "safedock/learning/rl/process_group.h"

namespace safedock::testing {

/// What the members of a thread group share: one slot per rank and a barrier.
class ThreadExchange {
 public:
  explicit ThreadExchange(int size) : slots_(static_cast<std::size_t>(size)), barrier_(size) {}
  /// Every rank's bytes on every rank: each writes its slot, all meet, all copy, all
  /// meet again (so no slot is overwritten before every rank has read it).
  std::vector<std::string> AllGather(int rank, const std::string& bytes) {
    slots_[static_cast<std::size_t>(rank)] = bytes;
    barrier_.arrive_and_wait();
    std::vector<std::string> all = slots_;
    barrier_.arrive_and_wait();
    return all;
  }
  int size() const { return static_cast<int>(slots_.size()); }

 private:
  std::vector<std::string> slots_;
  std::barrier<> barrier_;
};

/// Rank `rank` of a group whose members run on threads and meet in `exchange`.
class ThreadProcessGroup final : public rl::ProcessGroup {
 public:
  ThreadProcessGroup(std::shared_ptr<ThreadExchange> exchange, int rank) : exchange_(std::move(exchange)), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return exchange_->size(); }
  std::vector<std::string> AllGather(const std::string& bytes) const override {
    return exchange_->AllGather(rank_, bytes);
  }

 private:
  std::shared_ptr<ThreadExchange> exchange_;
  int rank_;
};

}  // namespace safedock::testing
