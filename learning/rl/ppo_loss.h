#pragma once
/// @file
/// ComputePpoLoss: RLlib's PPO loss for a diagonal-Gaussian policy with a
/// state-dependent log-std, and its exact gradient through the policy and value Mlps.

#include <Eigen/Core>

#include "safedock/learning/nn/mlp.h"

namespace safedock::rl {

/// Coefficients of the PPO loss (defaults as RLlib's PPO).
struct PpoLossConfig {
  double clip_param = 0.3;      ///< eps of the ratio clip [1 - eps, 1 + eps]; >= 0
  double vf_clip_param = 10.0;  ///< cap on the squared value error (RLlib's clip); > 0
  double kl_coeff = 0.2;        ///< weight of KL(old || new); >= 0
  double vf_loss_coeff = 1.0;   ///< weight of the value loss; >= 0
  double entropy_coeff = 0.0;   ///< weight of the entropy bonus; >= 0
};

/// One (mini)batch of n samples, column-major like learning/nn. Everything "old" was
/// recorded by the behaviour policy when the actions were taken.
struct PpoBatch {
  Eigen::MatrixXd observations;  ///< d_obs x n, the policy's and value net's input
  Eigen::MatrixXd actions;       ///< d_act x n
  Eigen::VectorXd old_logp;      ///< n, log pi_old(a_t | s_t)
  Eigen::MatrixXd old_mean;      ///< d_act x n, the old policy's mean
  Eigen::MatrixXd old_log_std;   ///< d_act x n, the old policy's log-std
  Eigen::VectorXd advantages;    ///< n, A_t (normalized or not: used as given)
  Eigen::VectorXd returns;       ///< n, value targets R_t
};

/// The batch means of the loss terms.
struct PpoLossResult {
  double total = 0.0;          ///< the minimized loss (see ComputePpoLoss)
  double surrogate = 0.0;      ///< mean of the clipped surrogate objective (maximized)
  double kl = 0.0;             ///< mean KL(old || new)
  double entropy = 0.0;        ///< mean entropy of the new distribution
  double value_loss = 0.0;     ///< mean min((V - R)^2, vf_clip_param)
  double clip_fraction = 0.0;  ///< fraction of samples with |ratio - 1| > clip_param
};

/// RLlib's PPO loss (ppo_torch_policy) for a diagonal Gaussian policy. `policy` maps
/// d_obs -> 2 d_act: rows [0, d_act) are the mean, rows [d_act, 2 d_act) the log-std
/// of pi_new(. | s); `value` maps d_obs -> 1. Per sample t, with
/// ratio_t = exp(log pi_new(a_t | s_t) - old_logp_t):
///
///   surrogate_t  = min(ratio_t A_t, clip(ratio_t, 1 - eps, 1 + eps) A_t)
///   kl_t         = KL(pi_old || pi_new)   (old mean/log-std from the batch)
///   entropy_t    = H(pi_new)
///   value_loss_t = min((V_t - R_t)^2, vf_clip_param)
///   total        = mean_t(-surrogate_t + kl_coeff kl_t + vf_loss_coeff value_loss_t
///                         - entropy_coeff entropy_t)
///
/// The value loss is RLlib's: it clips the squared error itself (no V_old, unlike
/// OpenAI baselines' max((V - R)^2, (V_old + clip(V - V_old) - R)^2)); a sample whose
/// squared error exceeds vf_clip_param contributes a constant and no gradient.
///
/// T is the networks' scalar (float for training, double for gradient checks); the
/// loss terms are evaluated in double either way. Runs Forward on both networks, then
/// ZEROES both networks' gradients and runs Backward, so that afterwards their accumulated gradients are exactly
/// d total / d parameters (the gradient of the active branch where min/clip are not
/// differentiable: zero for a sample whose clipped surrogate is selected with the
/// ratio outside the clip range; at exact ties the unclipped branch). Throws
/// std::invalid_argument for inconsistent shapes, an empty batch or out-of-range
/// coefficients.
template <typename T>
PpoLossResult ComputePpoLoss(nn::Mlp<T>& policy, nn::Mlp<T>& value, const PpoBatch& batch,
                             const PpoLossConfig& config);

/// Checks what ComputePpoLoss checks (config, batch shapes, network sizes) without
/// evaluating anything; throws std::invalid_argument as it would.
template <typename T>
void CheckPpoInputs(const nn::Mlp<T>& policy, const nn::Mlp<T>& value, const PpoBatch& batch,
                    const PpoLossConfig& config);

/// The mean KL(old || new) over the batch, the policy evaluated forward only, `chunk`
/// (>= 1) columns at a time (so a large batch never resizes the policy's workspace
/// beyond a minibatch). Shapes as ComputePolicyLoss.
template <typename T>
double MeanKl(nn::Mlp<T>& policy, const PpoBatch& batch, int chunk);

/// The policy half of ComputePpoLoss: fills surrogate, kl, entropy and
/// clip_fraction (value_loss = 0, total = -surrogate + kl_coeff kl - entropy_coeff
/// entropy) and leaves exactly its gradient in `policy` (zeroed first). The two
/// halves touch disjoint networks, so they may run on two threads at once.
template <typename T>
PpoLossResult ComputePolicyLoss(nn::Mlp<T>& policy, const PpoBatch& batch, const PpoLossConfig& config);

/// The value half of ComputePpoLoss: fills value_loss (total = vf_loss_coeff
/// value_loss) and leaves exactly its gradient in `value` (zeroed first).
template <typename T>
PpoLossResult ComputeValueLoss(nn::Mlp<T>& value, const PpoBatch& batch, const PpoLossConfig& config);

}  // namespace safedock::rl
