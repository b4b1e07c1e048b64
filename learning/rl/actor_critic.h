#pragma once
/// @file
/// ActorCritic: the Gaussian policy network, the value network and the observation normaliser of a PPO learner.

#include <iosfwd>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "safedock/learning/nn/mlp.h"
#include "safedock/learning/rl/running_mean_std.h"

namespace safedock::rl {

/// Sizes and options of the two networks (RLlib's PPO defaults).
struct ActorCriticConfig {
  std::vector<int> hidden = {256, 256};             ///< hidden layer widths of each network
  nn::Activation activation = nn::Activation::kTanh;  ///< hidden activation
  bool normalize_observations = false;              ///< running mean/std filter (RLlib's MeanStdFilter); off = NoFilter
};

/// A diagonal-Gaussian policy with a state-dependent log-std (policy Mlp d_obs ->
/// 2 d_act: mean rows, then log-std rows) and a separate value Mlp d_obs -> 1, both
/// fed the (optionally normalised) observation. Actions live in [-1, 1]-normalised
/// space (the environment clips and scales them). The networks are float; the
/// interface is double (inputs are rounded to float, outputs widened).
class ActorCritic {
 public:
  using Network = nn::Mlp<float>;

  /// Networks for `observation_size` -> `action_size`, orthogonally initialised from
  /// `rng` (hidden gain sqrt 2, policy head 0.01, value head 1; biases 0).
  ActorCritic(int observation_size, int action_size, const ActorCriticConfig& config, std::mt19937_64& rng);

  int observation_size() const { return policy_.in_dim(); }
  int action_size() const { return policy_.out_dim() / 2; }
  const ActorCriticConfig& config() const { return config_; }
  Network& policy() { return policy_; }
  const Network& policy() const { return policy_; }
  Network& value() { return value_; }
  const Network& value() const { return value_; }
  /// The observation statistics (used only if config().normalize_observations).
  RunningMeanStd& normalizer() { return normalizer_; }
  const RunningMeanStd& normalizer() const { return normalizer_; }

  /// The networks' input for raw observations (d_obs x n): normalised with the
  /// current statistics if enabled, else a copy.
  void Preprocess(const Eigen::Ref<const Eigen::MatrixXd>& raw, Eigen::MatrixXd* input) const;
  /// Policy mean and log-std (d_act x n each) for network inputs `input` (Mlp::Infer:
  /// each column's result is independent of the batch's width and of the other columns).
  void Distribution(const Eigen::Ref<const Eigen::MatrixXd>& input, Eigen::MatrixXd* mean,
                    Eigen::MatrixXd* log_std) const;
  /// V(s) (n) for network inputs `input` (Mlp::Infer, as Distribution).
  void Values(const Eigen::Ref<const Eigen::MatrixXd>& input, Eigen::VectorXd* values) const;

  /// Writes config, both networks and the normaliser exactly (versioned text).
  void Write(std::ostream& os) const;
  /// Reads what Write wrote; throws std::runtime_error naming the problem.
  static ActorCritic Read(std::istream& is);

 private:
  ActorCritic(ActorCriticConfig config, Network policy, Network value, RunningMeanStd normalizer);
  ActorCriticConfig config_;
  Network policy_;
  Network value_;
  RunningMeanStd normalizer_;
};

}  // namespace safedock::rl
