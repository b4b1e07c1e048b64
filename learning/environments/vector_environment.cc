#include "safedock/learning/environments/vector_environment.h"

#include <stdexcept>
#include <string>

#include "safedock/common/thread_pool.h"

namespace safedock::rl {

VectorEnvironment::VectorEnvironment(const EnvironmentFactory& factory, int num_environments, int num_threads) {
  if (num_environments < 1) {
    throw std::invalid_argument("VectorEnvironment: num_environments must be >= 1, got " +
                                std::to_string(num_environments));
  }
  if (num_threads < 1) {
    throw std::invalid_argument("VectorEnvironment: num_threads must be >= 1, got " + std::to_string(num_threads));
  }
  for (int i = 0; i < num_environments; ++i) {
    auto env = factory(i);
    if (!env) throw std::invalid_argument("VectorEnvironment: the factory returned null for environment " + std::to_string(i));
    if (i == 0) {
      observation_size_ = env->observation_size();
      action_size_ = env->action_size();
    } else if (env->observation_size() != observation_size_ || env->action_size() != action_size_) {
      throw std::invalid_argument("VectorEnvironment: environment " + std::to_string(i) + " has sizes " +
                                  std::to_string(env->observation_size()) + " -> " + std::to_string(env->action_size()) +
                                  ", environment 0 has " + std::to_string(observation_size_) + " -> " +
                                  std::to_string(action_size_));
    }
    envs_.push_back(std::move(env));
  }
  pool_ = std::make_unique<ThreadPool>(std::min(num_threads, num_environments));
}

VectorEnvironment::~VectorEnvironment() = default;

int VectorEnvironment::num_threads() const { return pool_->num_threads(); }

void VectorEnvironment::ResetAll(const std::vector<std::uint64_t>& seeds, Eigen::MatrixXd* observations) {
  ResetSome(std::vector<char>(envs_.size(), 1), seeds, observations);
}

void VectorEnvironment::ResetSome(const std::vector<char>& reset, const std::vector<std::uint64_t>& seeds,
                                  Eigen::MatrixXd* observations) {
  const int n = num_environments();
  if (static_cast<int>(seeds.size()) != n || static_cast<int>(reset.size()) != n) {
    throw std::invalid_argument("VectorEnvironment::Reset: need one seed and flag per environment (" +
                                std::to_string(n) + "), got " + std::to_string(seeds.size()));
  }
  if (observations->rows() != observation_size_ || observations->cols() != n) {
    observations->setZero(observation_size_, n);
  }
  pool_->ParallelFor(n, [&](int i) {
    if (reset[static_cast<std::size_t>(i)]) envs_[static_cast<std::size_t>(i)]->Reset(seeds[static_cast<std::size_t>(i)], observations->col(i));
  });
}

void VectorEnvironment::Step(const Eigen::MatrixXd& actions, const std::vector<char>& active,
                             Eigen::MatrixXd* observations, std::vector<StepResult>* results) {
  const int n = num_environments();
  if (actions.rows() != action_size_ || actions.cols() != n) {
    throw std::invalid_argument("VectorEnvironment::Step: actions must be " + std::to_string(action_size_) + " x " +
                                std::to_string(n) + ", got " + std::to_string(actions.rows()) + " x " +
                                std::to_string(actions.cols()));
  }
  if (static_cast<int>(active.size()) != n) {
    throw std::invalid_argument("VectorEnvironment::Step: need one active flag per environment");
  }
  if (observations->rows() != observation_size_ || observations->cols() != n) {
    throw std::invalid_argument("VectorEnvironment::Step: observations must be " + std::to_string(observation_size_) +
                                " x " + std::to_string(n) + " (from ResetAll)");
  }
  results->resize(static_cast<std::size_t>(n));
  pool_->ParallelFor(n, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    if (active[k]) (*results)[k] = envs_[k]->Step(actions.col(i), observations->col(i));
  });
}

}  // namespace safedock::rl
