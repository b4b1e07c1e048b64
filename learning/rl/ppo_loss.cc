#include "safedock/learning/rl/ppo_loss.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "safedock/learning/nn/check_shape.h"

#include "safedock/learning/nn/diagonal_gaussian.h"

namespace safedock::rl {
namespace {

void CheckShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  nn::CheckShape("ComputePpoLoss", what, rows, cols, want_rows, want_cols);
}

void CheckConfig(const PpoLossConfig& c) {
  if (!(c.clip_param >= 0.0)) throw std::invalid_argument("ComputePpoLoss: clip_param must be >= 0");
  if (!(c.vf_clip_param > 0.0)) throw std::invalid_argument("ComputePpoLoss: vf_clip_param must be > 0");
  if (!(c.kl_coeff >= 0.0)) throw std::invalid_argument("ComputePpoLoss: kl_coeff must be >= 0");
  if (!(c.vf_loss_coeff >= 0.0)) throw std::invalid_argument("ComputePpoLoss: vf_loss_coeff must be >= 0");
  if (!(c.entropy_coeff >= 0.0)) throw std::invalid_argument("ComputePpoLoss: entropy_coeff must be >= 0");
}

}  // namespace

PpoLossResult ComputePpoLoss(nn::Mlp& policy, nn::Mlp& value, const PpoBatch& batch, const PpoLossConfig& config) {
  CheckConfig(config);
  const Eigen::Index n = batch.observations.cols();
  const Eigen::Index d_obs = batch.observations.rows();
  const Eigen::Index d_act = batch.actions.rows();
  if (n == 0) throw std::invalid_argument("ComputePpoLoss: empty batch");
  if (d_act == 0) throw std::invalid_argument("ComputePpoLoss: zero action dimension");
  CheckShape("actions", batch.actions.rows(), batch.actions.cols(), d_act, n);
  CheckShape("old_logp", batch.old_logp.rows(), 1, n, 1);
  CheckShape("old_mean", batch.old_mean.rows(), batch.old_mean.cols(), d_act, n);
  CheckShape("old_log_std", batch.old_log_std.rows(), batch.old_log_std.cols(), d_act, n);
  CheckShape("advantages", batch.advantages.rows(), 1, n, 1);
  CheckShape("returns", batch.returns.rows(), 1, n, 1);
  CheckShape("policy (out x in)", policy.out_dim(), policy.in_dim(), 2 * d_act, d_obs);
  CheckShape("value (out x in)", value.out_dim(), value.in_dim(), 1, d_obs);

  // Forward. The two networks keep separate workspaces, so both outputs stay valid.
  const Eigen::MatrixXd& pi_out = policy.Forward(batch.observations);
  const Eigen::MatrixXd& v_out = value.Forward(batch.observations);
  const auto mean = pi_out.topRows(d_act);
  const auto log_std = pi_out.bottomRows(d_act);

  const Eigen::VectorXd logp = nn::DiagonalGaussian::LogProb(mean, log_std, batch.actions);
  const Eigen::VectorXd kl = nn::DiagonalGaussian::Kl(batch.old_mean, batch.old_log_std, mean, log_std);
  const Eigen::VectorXd entropy = nn::DiagonalGaussian::Entropy(log_std);
  Eigen::MatrixXd dlogp_dmean, dlogp_dlog_std;
  nn::DiagonalGaussian::LogProbGradients(mean, log_std, batch.actions, &dlogp_dmean, &dlogp_dlog_std);

  const double inv_n = 1.0 / static_cast<double>(n);
  const double eps = config.clip_param;
  Eigen::MatrixXd d_pi(2 * d_act, n);  // d total / d policy output
  Eigen::MatrixXd d_v(1, n);           // d total / d value output
  PpoLossResult r;
  int clipped_count = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double a = batch.advantages(t);
    const double ratio = std::exp(logp(t) - batch.old_logp(t));
    const double unclipped = ratio * a;
    const double clipped = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * a;
    if (std::abs(ratio - 1.0) > eps) ++clipped_count;
    // d surrogate / d logp_new: ratio A on the unclipped branch (selected at ties,
    // which include every ratio inside the clip range), 0 on the clipped one.
    double dsurr_dlogp = 0.0;
    if (unclipped <= clipped) {
      r.surrogate += unclipped;
      dsurr_dlogp = unclipped;
    } else {
      r.surrogate += clipped;
    }

    const double err = v_out(0, t) - batch.returns(t);
    const double sq = err * err;
    // RLlib: vf_loss = clamp((V - R)^2, 0, vf_clip_param); no gradient once capped.
    const double vl = std::min(sq, config.vf_clip_param);
    r.value_loss += vl;
    d_v(0, t) = sq < config.vf_clip_param ? inv_n * config.vf_loss_coeff * 2.0 * err : 0.0;

    for (Eigen::Index i = 0; i < d_act; ++i) {
      // KL(old || new) per dimension = ls_n - ls_o + (s_o^2 + (mu_o - mu_n)^2) / (2 s_n^2) - 1/2:
      //   d/d mu_n = (mu_n - mu_o) / s_n^2,  d/d ls_n = 1 - (s_o^2 + (mu_o - mu_n)^2) / s_n^2.
      // Entropy per dimension = ls_n + const: d/d ls_n = 1.
      const double diff = mean(i, t) - batch.old_mean(i, t);
      const double inv_var_new = std::exp(-2.0 * log_std(i, t));
      const double var_old = std::exp(2.0 * batch.old_log_std(i, t));
      const double dkl_dmean = diff * inv_var_new;
      const double dkl_dlog_std = 1.0 - (var_old + diff * diff) * inv_var_new;
      d_pi(i, t) = inv_n * (-dsurr_dlogp * dlogp_dmean(i, t) + config.kl_coeff * dkl_dmean);
      d_pi(d_act + i, t) = inv_n * (-dsurr_dlogp * dlogp_dlog_std(i, t) + config.kl_coeff * dkl_dlog_std -
                                    config.entropy_coeff);
    }
  }
  r.surrogate *= inv_n;
  r.value_loss *= inv_n;
  r.kl = kl.mean();
  r.entropy = entropy.mean();
  r.clip_fraction = static_cast<double>(clipped_count) * inv_n;
  r.total = -r.surrogate + config.kl_coeff * r.kl + config.vf_loss_coeff * r.value_loss -
            config.entropy_coeff * r.entropy;

  policy.ZeroGrad();
  value.ZeroGrad();
  policy.Backward(d_pi);
  value.Backward(d_v);
  return r;
}

}  // namespace safedock::rl
