#pragma once
/// @file
/// DiagonalGaussian: log-probability, its gradients, entropy, KL divergence and
/// sampling of N(mean, diag(exp(log_std))^2), the action distribution of a Gaussian
/// policy.

#include <random>

#include <Eigen/Core>

namespace safedock::nn {

/// Closed forms for diagonal Gaussians over d-dimensional vectors, batched like the
/// rest of learning/nn: `mean` and `x` are d x n (one column per sample); `log_std`
/// is d x n, or d x 1 for one standard deviation shared by every column (a
/// state-independent log-std parameter). Results are one value per column. Shapes
/// are checked (std::invalid_argument). With s = exp(log_std):
///
///   log p(x)      = -1/2 sum ((x - mean) / s)^2 - sum log_std - d/2 log(2 pi)
///   d log p/dmean = (x - mean) / s^2
///   d log p/dlog_std = ((x - mean) / s)^2 - 1
///   H             = sum log_std + d/2 (1 + log(2 pi))
///   KL(p || q)    = sum [log_std_q - log_std_p + (s_p^2 + (mean_p - mean_q)^2) / (2 s_q^2) - 1/2]
class DiagonalGaussian {
 public:
  DiagonalGaussian() = delete;

  static Eigen::VectorXd LogProb(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                                 const Eigen::Ref<const Eigen::MatrixXd>& log_std,
                                 const Eigen::Ref<const Eigen::MatrixXd>& x);

  /// The gradients of each column's log p(x) with respect to that column's mean and
  /// log_std, both d x n (also for a shared d x 1 log_std: sum the columns for the
  /// gradient of the shared parameter).
  static void LogProbGradients(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                               const Eigen::Ref<const Eigen::MatrixXd>& log_std,
                               const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* d_mean,
                               Eigen::MatrixXd* d_log_std);

  /// Differential entropy per column of log_std (d x n or d x 1).
  static Eigen::VectorXd Entropy(const Eigen::Ref<const Eigen::MatrixXd>& log_std);

  /// KL(p || q) per column; log_std of either side may be d x 1 (shared).
  static Eigen::VectorXd Kl(const Eigen::Ref<const Eigen::MatrixXd>& mean_p,
                            const Eigen::Ref<const Eigen::MatrixXd>& log_std_p,
                            const Eigen::Ref<const Eigen::MatrixXd>& mean_q,
                            const Eigen::Ref<const Eigen::MatrixXd>& log_std_q);

  /// x = mean + exp(log_std) .* z with z standard normal (nn::StandardNormal: portable
  /// and deterministic for a given generator state), d x n.
  static Eigen::MatrixXd Sample(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                                const Eigen::Ref<const Eigen::MatrixXd>& log_std, std::mt19937_64& rng);
};

}  // namespace safedock::nn
