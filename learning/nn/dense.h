#pragma once
/// @file
/// Dense: a fully connected layer y = W x + b over a batch of column samples.

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace safedock::nn {

/// A fully connected layer y = W x + b.
///
/// Batches are column-major: X is in_dim x batch (one column per sample) and
/// Y is out_dim x batch. W is out_dim x in_dim, b has out_dim entries. The
/// gradients dW and db are ACCUMULATED by Backward (summed over the batch and over
/// calls) until ZeroGrad.
///
/// Allocation: Forward and Backward write into caller-provided matrices of the right
/// shape (Eigen::Ref, so a block of a larger matrix works too) and allocate nothing
/// themselves; Eigen's matrix product keeps its blocking buffers on the stack up to
/// EIGEN_STACK_ALLOCATION_LIMIT (128 KB by default). Shapes are checked; a mismatch
/// throws std::invalid_argument. The outputs must not alias the inputs.
class Dense {
 public:
  /// A layer with W = 0, b = 0 and zero gradients. Both sizes must be positive.
  Dense(int in_dim, int out_dim);

  int in_dim() const { return static_cast<int>(weight_.cols()); }
  int out_dim() const { return static_cast<int>(weight_.rows()); }
  /// out_dim * in_dim + out_dim.
  int num_parameters() const { return out_dim() * in_dim() + out_dim(); }

  Eigen::MatrixXd& weight() { return weight_; }
  const Eigen::MatrixXd& weight() const { return weight_; }
  Eigen::VectorXd& bias() { return bias_; }
  const Eigen::VectorXd& bias() const { return bias_; }
  const Eigen::MatrixXd& weight_grad() const { return weight_grad_; }
  const Eigen::VectorXd& bias_grad() const { return bias_grad_; }
  Eigen::MatrixXd& weight_grad() { return weight_grad_; }
  Eigen::VectorXd& bias_grad() { return bias_grad_; }

  /// Y = W X + b (b added to every column). X: in_dim x n, Y: out_dim x n.
  void Forward(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const;

  /// Given the layer input X (as passed to Forward) and dL/dY, accumulates
  /// dW += dY X^T and db += sum over columns of dY, and writes dX = W^T dY
  /// (in_dim x n).
  void Backward(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& dy,
                Eigen::Ref<Eigen::MatrixXd> dx);

  /// The parameter half of Backward only (no dX), e.g. for a first layer.
  void AccumulateGradients(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& dy);

  /// dW = 0, db = 0.
  void ZeroGrad();

  /// W = gain * (a random orthogonal matrix), b = 0. For out_dim >= in_dim the
  /// columns are orthonormal (W^T W = gain^2 I), otherwise the rows (W W^T = gain^2 I).
  /// The matrix is Q of the Householder QR of a standard Gaussian matrix, with the
  /// columns' signs fixed by sign(diag R) (as PyTorch's orthogonal_). Deterministic
  /// for a given generator state and independent of the standard library's
  /// distributions (the Gaussian draws are this file's own Box-Muller).
  void InitOrthogonal(double gain, std::mt19937_64& rng);

  /// W ~ U(-a, a) with a = gain * sqrt(6 / (in_dim + out_dim)) (Glorot & Bengio),
  /// b = 0. Deterministic for a given generator state.
  void InitXavierUniform(double gain, std::mt19937_64& rng);

 private:
  Eigen::MatrixXd weight_;
  Eigen::VectorXd bias_;
  Eigen::MatrixXd weight_grad_;
  Eigen::VectorXd bias_grad_;
};

/// A uniform double in [0, 1) from the top 53 bits of one draw (portable, unlike
/// std::uniform_real_distribution).
double UniformUnit(std::mt19937_64& rng);

/// A standard normal draw (Box-Muller over UniformUnit; portable).
double StandardNormal(std::mt19937_64& rng);

}  // namespace safedock::nn
