#pragma once
/// @file
/// Dense: a fully connected layer y = W x + b over a batch of column samples.

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "safedock/learning/nn/activation_kind.h"

namespace safedock::nn {

/// A fully connected layer y = W x + b, in float (training and inference) or
/// double (exact gradient checks).
///
/// Batches are column-major: X is in_dim x batch (one column per sample) and
/// Y is out_dim x batch. W is out_dim x in_dim, b has out_dim entries. The
/// gradients dW and db are ACCUMULATED by Backward (summed over the batch and over
/// calls) until ZeroGrad.
///
/// The products run in the kernels chosen for this CPU (ActiveDenseKernels). Forward
/// and Backward write into caller-provided matrices of the right shape (Eigen::Ref,
/// so a block of a larger matrix works too); the kernels' matrix products allocate
/// their blocking workspace. Shapes are checked; a mismatch throws
/// std::invalid_argument. The outputs must not alias the inputs.
template <typename T>
class Dense {
 public:
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  /// A layer with W = 0, b = 0 and zero gradients. Both sizes must be positive.
  Dense(int in_dim, int out_dim);

  int in_dim() const { return static_cast<int>(weight_.cols()); }
  int out_dim() const { return static_cast<int>(weight_.rows()); }
  /// out_dim * in_dim + out_dim.
  int num_parameters() const { return out_dim() * in_dim() + out_dim(); }

  Matrix& weight() { return weight_; }
  const Matrix& weight() const { return weight_; }
  Vector& bias() { return bias_; }
  const Vector& bias() const { return bias_; }
  const Matrix& weight_grad() const { return weight_grad_; }
  const Vector& bias_grad() const { return bias_grad_; }
  Matrix& weight_grad() { return weight_grad_; }
  Vector& bias_grad() { return bias_grad_; }

  /// Y = f(W X + b) (b added to every column; f = identity by default). X: in_dim x n,
  /// Y: out_dim x n.
  void Forward(const Eigen::Ref<const Matrix>& x, Eigen::Ref<Matrix> y,
               Activation activation = Activation::kIdentity) const;

  /// Given the layer input X (as passed to Forward) and dL/dY, accumulates
  /// dW += dY X^T and db += sum over columns of dY, and writes dX = W^T dY
  /// (in_dim x n).
  void Backward(const Eigen::Ref<const Matrix>& x, const Eigen::Ref<const Matrix>& dy,
                Eigen::Ref<Matrix> dx);

  /// The parameter half of Backward only (no dX), e.g. for a first layer.
  void AccumulateGradients(const Eigen::Ref<const Matrix>& x, const Eigen::Ref<const Matrix>& dy);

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
  Matrix weight_;
  Vector bias_;
  Matrix weight_grad_;
  Vector bias_grad_;
};

extern template class Dense<float>;
extern template class Dense<double>;

/// A uniform double in [0, 1) from the top 53 bits of one draw (portable, unlike
/// std::uniform_real_distribution).
double UniformUnit(std::mt19937_64& rng);

/// A standard normal draw (Box-Muller over UniformUnit; portable).
double StandardNormal(std::mt19937_64& rng);

}  // namespace safedock::nn
