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

// The batch's own consistency; the networks are checked by each half.
void CheckBatch(const PpoBatch& batch) {
  const Eigen::Index n = batch.observations.cols();
  const Eigen::Index d_act = batch.actions.rows();
  if (n == 0) throw std::invalid_argument("ComputePpoLoss: empty batch");
  if (d_act == 0) throw std::invalid_argument("ComputePpoLoss: zero action dimension");
  CheckShape("actions", batch.actions.rows(), batch.actions.cols(), d_act, n);
  CheckShape("old_logp", batch.old_logp.rows(), 1, n, 1);
  CheckShape("old_mean", batch.old_mean.rows(), batch.old_mean.cols(), d_act, n);
  CheckShape("old_log_std", batch.old_log_std.rows(), batch.old_log_std.cols(), d_act, n);
  CheckShape("advantages", batch.advantages.rows(), 1, n, 1);
  CheckShape("returns", batch.returns.rows(), 1, n, 1);
}

template <typename T>
void CheckPolicy(const nn::Mlp<T>& policy, const PpoBatch& batch) {
  CheckShape("policy (out x in)", policy.out_dim(), policy.in_dim(), 2 * batch.actions.rows(),
             batch.observations.rows());
}

template <typename T>
void CheckValue(const nn::Mlp<T>& value, const PpoBatch& batch) {
  CheckShape("value (out x in)", value.out_dim(), value.in_dim(), 1, batch.observations.rows());
}

// The clipped surrogate of sample t and d surrogate / d logp_new: ratio A on the
// unclipped branch (selected at ties, which include every ratio inside the clip
// range), 0 on the clipped one.
struct Surrogate {
  double value;
  double dlogp;
  bool outside_clip;
};

Surrogate ClippedSurrogate(double logp, double old_logp, double advantage, double eps) {
  const double ratio = std::exp(logp - old_logp);
  const double unclipped = ratio * advantage;
  const double clipped = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * advantage;
  const bool outside = std::abs(ratio - 1.0) > eps;
  if (unclipped <= clipped) return {unclipped, unclipped, outside};
  return {clipped, 0.0, outside};
}

}  // namespace

template <typename T>
PpoLossResult ComputePolicyLoss(nn::Mlp<T>& policy, const PpoBatch& batch, const PpoLossConfig& config) {
  CheckConfig(config);
  CheckBatch(batch);
  CheckPolicy(policy, batch);
  const Eigen::Index n = batch.observations.cols();
  const Eigen::Index d_act = batch.actions.rows();
  const Eigen::MatrixXd pi_out = policy.Forward(batch.observations.cast<T>()).template cast<double>();
  const auto mean = pi_out.topRows(d_act);
  const auto log_std = pi_out.bottomRows(d_act);

  const Eigen::VectorXd logp = nn::DiagonalGaussian::LogProb(mean, log_std, batch.actions);
  const Eigen::VectorXd kl = nn::DiagonalGaussian::Kl(batch.old_mean, batch.old_log_std, mean, log_std);
  const Eigen::VectorXd entropy = nn::DiagonalGaussian::Entropy(log_std);
  Eigen::MatrixXd dlogp_dmean, dlogp_dlog_std;
  nn::DiagonalGaussian::LogProbGradients(mean, log_std, batch.actions, &dlogp_dmean, &dlogp_dlog_std);

  const double inv_n = 1.0 / static_cast<double>(n);
  typename nn::Mlp<T>::Matrix d_pi(2 * d_act, n);  // d total / d policy output
  PpoLossResult r;
  int clipped_count = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const Surrogate s = ClippedSurrogate(logp(t), batch.old_logp(t), batch.advantages(t), config.clip_param);
    r.surrogate += s.value;
    if (s.outside_clip) ++clipped_count;
    for (Eigen::Index i = 0; i < d_act; ++i) {
      // KL(old || new) per dimension = ls_n - ls_o + (s_o^2 + (mu_o - mu_n)^2) / (2 s_n^2) - 1/2:
      //   d/d mu_n = (mu_n - mu_o) / s_n^2,  d/d ls_n = 1 - (s_o^2 + (mu_o - mu_n)^2) / s_n^2.
      // Entropy per dimension = ls_n + const: d/d ls_n = 1.
      const double diff = mean(i, t) - batch.old_mean(i, t);
      const double inv_var_new = std::exp(-2.0 * log_std(i, t));
      const double var_old = std::exp(2.0 * batch.old_log_std(i, t));
      const double dkl_dmean = diff * inv_var_new;
      const double dkl_dlog_std = 1.0 - (var_old + diff * diff) * inv_var_new;
      d_pi(i, t) = static_cast<T>(inv_n * (-s.dlogp * dlogp_dmean(i, t) + config.kl_coeff * dkl_dmean));
      d_pi(d_act + i, t) = static_cast<T>(
          inv_n * (-s.dlogp * dlogp_dlog_std(i, t) + config.kl_coeff * dkl_dlog_std - config.entropy_coeff));
    }
  }
  r.surrogate *= inv_n;
  r.kl = kl.mean();
  r.entropy = entropy.mean();
  r.clip_fraction = static_cast<double>(clipped_count) * inv_n;
  r.total = -r.surrogate + config.kl_coeff * r.kl - config.entropy_coeff * r.entropy;
  policy.ZeroGrad();
  policy.AccumulateGradients(d_pi);
  return r;
}

template <typename T>
PpoLossResult ComputeValueLoss(nn::Mlp<T>& value, const PpoBatch& batch, const PpoLossConfig& config) {
  CheckConfig(config);
  CheckBatch(batch);
  CheckValue(value, batch);
  const Eigen::Index n = batch.observations.cols();
  const auto& v_out = value.Forward(batch.observations.cast<T>());
  const double inv_n = 1.0 / static_cast<double>(n);
  typename nn::Mlp<T>::Matrix d_v(1, n);  // d total / d value output
  PpoLossResult r;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double err = static_cast<double>(v_out(0, t)) - batch.returns(t);
    const double sq = err * err;
    // RLlib: vf_loss = clamp((V - R)^2, 0, vf_clip_param); no gradient once capped.
    r.value_loss += std::min(sq, config.vf_clip_param);
    d_v(0, t) = static_cast<T>(sq < config.vf_clip_param ? inv_n * config.vf_loss_coeff * 2.0 * err : 0.0);
  }
  r.value_loss *= inv_n;
  r.total = config.vf_loss_coeff * r.value_loss;
  value.ZeroGrad();
  value.AccumulateGradients(d_v);
  return r;
}

template <typename T>
void CheckPpoInputs(const nn::Mlp<T>& policy, const nn::Mlp<T>& value, const PpoBatch& batch,
                    const PpoLossConfig& config) {
  CheckConfig(config);
  CheckBatch(batch);
  CheckPolicy(policy, batch);
  CheckValue(value, batch);
}

template <typename T>
double MeanKl(nn::Mlp<T>& policy, const PpoBatch& batch, int chunk) {
  CheckBatch(batch);
  CheckPolicy(policy, batch);
  if (chunk < 1) throw std::invalid_argument("MeanKl: chunk must be >= 1");
  const Eigen::Index n = batch.observations.cols();
  const Eigen::Index d_act = batch.actions.rows();
  double sum = 0.0;
  for (Eigen::Index begin = 0; begin < n; begin += chunk) {
    const Eigen::Index m = std::min<Eigen::Index>(chunk, n - begin);
    const Eigen::MatrixXd out =
        policy.Forward(batch.observations.middleCols(begin, m).template cast<T>()).template cast<double>();
    sum += nn::DiagonalGaussian::Kl(batch.old_mean.middleCols(begin, m), batch.old_log_std.middleCols(begin, m),
                                    out.topRows(d_act), out.bottomRows(d_act))
               .sum();
  }
  return sum / static_cast<double>(n);
}

template <typename T>
PpoLossResult ComputePpoLoss(nn::Mlp<T>& policy, nn::Mlp<T>& value, const PpoBatch& batch,
                             const PpoLossConfig& config) {
  CheckPpoInputs(policy, value, batch, config);
  PpoLossResult r = ComputePolicyLoss(policy, batch, config);
  const PpoLossResult v = ComputeValueLoss(value, batch, config);
  r.value_loss = v.value_loss;
  r.total += v.total;
  return r;
}

template PpoLossResult ComputePpoLoss(nn::Mlp<float>&, nn::Mlp<float>&, const PpoBatch&, const PpoLossConfig&);
template PpoLossResult ComputePpoLoss(nn::Mlp<double>&, nn::Mlp<double>&, const PpoBatch&, const PpoLossConfig&);
template void CheckPpoInputs(const nn::Mlp<float>&, const nn::Mlp<float>&, const PpoBatch&, const PpoLossConfig&);
template void CheckPpoInputs(const nn::Mlp<double>&, const nn::Mlp<double>&, const PpoBatch&, const PpoLossConfig&);
template double MeanKl(nn::Mlp<float>&, const PpoBatch&, int);
template double MeanKl(nn::Mlp<double>&, const PpoBatch&, int);
template PpoLossResult ComputePolicyLoss(nn::Mlp<float>&, const PpoBatch&, const PpoLossConfig&);
template PpoLossResult ComputePolicyLoss(nn::Mlp<double>&, const PpoBatch&, const PpoLossConfig&);
template PpoLossResult ComputeValueLoss(nn::Mlp<float>&, const PpoBatch&, const PpoLossConfig&);
template PpoLossResult ComputeValueLoss(nn::Mlp<double>&, const PpoBatch&, const PpoLossConfig&);

}  // namespace safedock::rl
