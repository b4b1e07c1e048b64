#pragma once
/// @file
/// PpoUpdater: one PPO update (several epochs of minibatch SGD with Adam) over a
/// collected batch, with RLlib's adaptive KL coefficient and advantage standardization.

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "safedock/learning/nn/adam.h"
#include "safedock/learning/nn/mlp.h"
#include "safedock/learning/rl/batch_reducer.h"
#include "safedock/learning/rl/ppo_loss.h"

namespace safedock {
class ThreadPool;
}  // namespace safedock

namespace safedock::rl {

/// Hyperparameters of one PPO update (RLlib's names and semantics).
struct PpoUpdateConfig {
  int num_epochs = 30;            ///< passes over the batch (RLlib num_sgd_iter); >= 1
  int minibatch_size = 128;       ///< samples per SGD step (RLlib sgd_minibatch_size); >= 1
  double learning_rate = 1e-4;    ///< Adam's learning rate for both networks (the seed's); >= 0
  double max_grad_norm = 0.0;     ///< global-norm clip per network (Adam's); 0: no clipping
  double kl_target = 0.01;        ///< target of the adaptive KL coefficient; > 0
  bool standardize_advantages = true;  ///< advantages -> (A - mean) / max(std, 1e-8) over the batch
  /// Loss coefficients; loss.kl_coeff is only the INITIAL KL coefficient (the updater
  /// keeps and adapts its own). The seed uses 0.1.
  PpoLossConfig loss{.kl_coeff = 0.1};
};

/// What one Update did. The mean_* are averages over all minibatch steps of the loss
/// terms evaluated before each step (as RLlib's learner stats).
struct PpoUpdateStats {
  double mean_total = 0.0;
  double mean_surrogate = 0.0;
  double mean_kl = 0.0;
  double mean_entropy = 0.0;
  double mean_value_loss = 0.0;
  double mean_clip_fraction = 0.0;
  double final_kl = 0.0;  ///< mean KL(old || new) over the whole batch after all epochs: drives the adaptation
  double kl_coeff_before = 0.0;
  double kl_coeff_after = 0.0;
  int minibatches = 0;  ///< num_epochs * ceil(n / minibatch_size)
};

/// Holds the optimizer state of a PPO learner: one Adam per network and the current
/// KL coefficient (all three belong in a checkpoint). The networks are float; the
/// policy and the value network are separate, so with two threads each minibatch
/// step runs the policy's loss, gradient and Adam step on one thread and the value
/// network's on the other. No sum is split between threads, so the result is
/// bit-identical for any thread count.
class PpoUpdater {
 public:
  using Network = nn::Mlp<float>;

  /// Adams sized for `policy` and `value`, with config.learning_rate and
  /// config.max_grad_norm; kl_coeff = config.loss.kl_coeff. Throws
  /// std::invalid_argument for an out-of-range config.
  PpoUpdater(const Network& policy, const Network& value, const PpoUpdateConfig& config);
  ~PpoUpdater();
  PpoUpdater(PpoUpdater&&) noexcept;
  PpoUpdater& operator=(PpoUpdater&&) noexcept;

  /// One PPO update of `policy` and `value` on `batch` (the "old" entries recorded by
  /// the behaviour policy). For each of num_epochs: shuffle the sample indices
  /// (Fisher-Yates written out, unbiased index draws from `rng`: identical across
  /// standard libraries), split them into minibatches of minibatch_size (the last,
  /// partial one included), and for each: ComputePpoLoss with the current kl_coeff,
  /// one Adam step per network, SetParameters. Then the mean KL of the whole batch
  /// under the updated policy adapts kl_coeff (RLlib): kl > 2 kl_target -> x1.5,
  /// kl < kl_target / 2 -> x0.5. Throws std::invalid_argument if the networks'
  /// parameter counts differ from the Adams' or the batch is inconsistent.
  PpoUpdateStats Update(Network& policy, Network& value, const PpoBatch& batch, std::mt19937_64& rng);

  /// Runs the two networks' halves of each step on `num_threads` threads (1 or 2;
  /// more are not used). Does not change any result. Throws std::invalid_argument for
  /// num_threads < 1.
  void set_num_threads(int num_threads);
  int num_threads() const;

  const PpoUpdateConfig& config() const { return config_; }
  double kl_coeff() const { return kl_coeff_; }
  /// Restores the KL coefficient (from a checkpoint); >= 0.
  void set_kl_coeff(double kl_coeff);
  /// Shares the update with other processes through `reducer` (not owned; null:
  /// this process alone). Every process must then pass batches of the same size.
  void set_reducer(const BatchReducer* reducer) { reducer_ = reducer; }
  nn::Adam<float>& policy_adam() { return policy_adam_; }
  const nn::Adam<float>& policy_adam() const { return policy_adam_; }
  nn::Adam<float>& value_adam() { return value_adam_; }
  const nn::Adam<float>& value_adam() const { return value_adam_; }

 private:
  void Gather(const PpoBatch& batch, const std::vector<Eigen::Index>& idx, std::size_t begin, PpoBatch* mb) const;
  void Step(Network& policy, Network& value, const PpoBatch& minibatch, const PpoLossConfig& loss,
            PpoUpdateStats* stats);
  void StandardizeAdvantages(const PpoBatch& batch);

  PpoUpdateConfig config_;
  nn::Adam<float> policy_adam_;
  nn::Adam<float> value_adam_;
  double kl_coeff_;
  const BatchReducer* reducer_ = nullptr;
  // Workspace, kept between updates.
  std::vector<Eigen::Index> indices_;
  Eigen::VectorXd advantages_;  // standardized (or copied) advantages of the batch
  PpoBatch minibatch_;          // minibatch_size samples
  PpoBatch tail_;               // the last, partial minibatch
  Network::Vector policy_params_, value_params_, policy_grad_, value_grad_;
  Eigen::VectorXd reduce_;  // a gradient in double for the reducer
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace safedock::rl
