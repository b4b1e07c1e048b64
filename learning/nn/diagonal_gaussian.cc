#include "safedock/learning/nn/diagonal_gaussian.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "safedock/learning/nn/dense.h"

namespace safedock::nn {
namespace {

const double kLog2Pi = std::log(2.0 * std::numbers::pi);

/// Checks that `log_std` is d x n or d x 1 for `n` columns of dimension `d`.
void CheckLogStd(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& log_std, Eigen::Index d,
                 Eigen::Index n) {
  if (log_std.rows() != d || (log_std.cols() != n && log_std.cols() != 1)) {
    throw std::invalid_argument(std::string("DiagonalGaussian: ") + what + " is " + std::to_string(log_std.rows()) +
                                "x" + std::to_string(log_std.cols()) + ", expected " + std::to_string(d) + "x" +
                                std::to_string(n) + " or " + std::to_string(d) + "x1");
  }
}

void CheckSame(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& a,
               const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    throw std::invalid_argument(std::string("DiagonalGaussian: ") + what + " shapes differ (" +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + " and " +
                                std::to_string(b.rows()) + "x" + std::to_string(b.cols()) + ")");
  }
}

/// log_std(i, j), broadcasting a single column.
double At(const Eigen::Ref<const Eigen::MatrixXd>& log_std, Eigen::Index i, Eigen::Index j) {
  return log_std(i, log_std.cols() == 1 ? 0 : j);
}

}  // namespace

Eigen::VectorXd DiagonalGaussian::LogProb(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                                          const Eigen::Ref<const Eigen::MatrixXd>& log_std,
                                          const Eigen::Ref<const Eigen::MatrixXd>& x) {
  CheckSame("mean and x", mean, x);
  CheckLogStd("log_std", log_std, mean.rows(), mean.cols());
  Eigen::VectorXd out(mean.cols());
  for (Eigen::Index j = 0; j < mean.cols(); ++j) {
    double sum = -0.5 * static_cast<double>(mean.rows()) * kLog2Pi;
    for (Eigen::Index i = 0; i < mean.rows(); ++i) {
      const double ls = At(log_std, i, j);
      const double z = (x(i, j) - mean(i, j)) * std::exp(-ls);
      sum -= 0.5 * z * z + ls;
    }
    out[j] = sum;
  }
  return out;
}

void DiagonalGaussian::LogProbGradients(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                                        const Eigen::Ref<const Eigen::MatrixXd>& log_std,
                                        const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* d_mean,
                                        Eigen::MatrixXd* d_log_std) {
  CheckSame("mean and x", mean, x);
  CheckLogStd("log_std", log_std, mean.rows(), mean.cols());
  d_mean->resize(mean.rows(), mean.cols());
  d_log_std->resize(mean.rows(), mean.cols());
  for (Eigen::Index j = 0; j < mean.cols(); ++j) {
    for (Eigen::Index i = 0; i < mean.rows(); ++i) {
      const double inv_s = std::exp(-At(log_std, i, j));
      const double z = (x(i, j) - mean(i, j)) * inv_s;
      (*d_mean)(i, j) = z * inv_s;
      (*d_log_std)(i, j) = z * z - 1.0;
    }
  }
}

Eigen::VectorXd DiagonalGaussian::Entropy(const Eigen::Ref<const Eigen::MatrixXd>& log_std) {
  const double d = static_cast<double>(log_std.rows());
  return (log_std.colwise().sum().transpose().array() + 0.5 * d * (1.0 + kLog2Pi)).matrix();
}

Eigen::VectorXd DiagonalGaussian::Kl(const Eigen::Ref<const Eigen::MatrixXd>& mean_p,
                                     const Eigen::Ref<const Eigen::MatrixXd>& log_std_p,
                                     const Eigen::Ref<const Eigen::MatrixXd>& mean_q,
                                     const Eigen::Ref<const Eigen::MatrixXd>& log_std_q) {
  CheckSame("mean_p and mean_q", mean_p, mean_q);
  CheckLogStd("log_std_p", log_std_p, mean_p.rows(), mean_p.cols());
  CheckLogStd("log_std_q", log_std_q, mean_p.rows(), mean_p.cols());
  Eigen::VectorXd out(mean_p.cols());
  for (Eigen::Index j = 0; j < mean_p.cols(); ++j) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < mean_p.rows(); ++i) {
      const double lp = At(log_std_p, i, j);
      const double lq = At(log_std_q, i, j);
      const double dm = mean_p(i, j) - mean_q(i, j);
      sum += lq - lp + (std::exp(2.0 * lp) + dm * dm) * 0.5 * std::exp(-2.0 * lq) - 0.5;
    }
    out[j] = sum;
  }
  return out;
}

Eigen::MatrixXd DiagonalGaussian::Sample(const Eigen::Ref<const Eigen::MatrixXd>& mean,
                                         const Eigen::Ref<const Eigen::MatrixXd>& log_std, std::mt19937_64& rng) {
  CheckLogStd("log_std", log_std, mean.rows(), mean.cols());
  Eigen::MatrixXd x(mean.rows(), mean.cols());
  for (Eigen::Index j = 0; j < mean.cols(); ++j) {
    for (Eigen::Index i = 0; i < mean.rows(); ++i) {
      x(i, j) = mean(i, j) + std::exp(At(log_std, i, j)) * StandardNormal(rng);
    }
  }
  return x;
}

}  // namespace safedock::nn
