#pragma once
/// @file
/// VectorEnvironment: many environments stepped together on a thread pool.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "safedock/learning/environments/environment.h"

namespace safedock {
class ThreadPool;
}

namespace safedock::rl {

/// Makes environment number `index` (each call a new, independent instance).
using EnvironmentFactory = std::function<std::unique_ptr<Environment>(int index)>;

/// N environments of one kind, reset and stepped as a batch, the N calls spread over
/// a thread pool. Environment i only ever touches its own state and column i of the
/// batches, so every result is identical for any thread count.
///
/// Batches are column-major like learning/nn: observations observation_size() x N,
/// actions action_size() x N.
class VectorEnvironment {
 public:
  /// `num_environments` >= 1 instances from `factory` (all of the same sizes), run on
  /// `num_threads` >= 1 threads in total. Throws std::invalid_argument otherwise.
  VectorEnvironment(const EnvironmentFactory& factory, int num_environments, int num_threads);
  ~VectorEnvironment();

  int num_environments() const { return static_cast<int>(envs_.size()); }
  int num_threads() const;
  int observation_size() const { return observation_size_; }
  int action_size() const { return action_size_; }
  /// Environment i.
  Environment& environment(int i) { return *envs_.at(static_cast<std::size_t>(i)); }
  const Environment& environment(int i) const { return *envs_.at(static_cast<std::size_t>(i)); }

  /// Resets environment i with seeds[i], writing column i of `observations`
  /// (resized to observation_size() x N).
  void ResetAll(const std::vector<std::uint64_t>& seeds, Eigen::MatrixXd* observations);
  /// Steps environment i with column i of `actions` where active[i] (others are left
  /// alone, their columns and results untouched), writing column i of
  /// `observations` and results[i]. An exception of environment i is rethrown (that
  /// of the smallest i if several fail).
  void Step(const Eigen::MatrixXd& actions, const std::vector<char>& active, Eigen::MatrixXd* observations,
            std::vector<StepResult>* results);
  /// Resets the environments with reset[i] set (seeds[i]) into their columns, in parallel.
  void ResetSome(const std::vector<char>& reset, const std::vector<std::uint64_t>& seeds,
                 Eigen::MatrixXd* observations);

 private:
  std::vector<std::unique_ptr<Environment>> envs_;
  std::unique_ptr<ThreadPool> pool_;
  int observation_size_ = 0;
  int action_size_ = 0;
};

}  // namespace safedock::rl
