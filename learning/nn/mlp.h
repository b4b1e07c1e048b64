#pragma once
/// @file
/// Mlp: a multilayer perceptron (Dense layers, hidden activation, linear output).

#include <cstdint>
#include <iosfwd>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "safedock/learning/nn/activation.h"
#include "safedock/learning/nn/dense.h"

namespace safedock::nn {

/// A multilayer perceptron in float (training, inference) or double (exact
/// gradient checks): sizes {in, h1, ..., out} give sizes.size() - 1 Dense
/// layers; every hidden layer is followed by the hidden activation, the output layer
/// is linear.
///
/// Batches are column-major (in x n in, out x n out). Forward keeps the activations
/// of every layer (in member workspace, resized only when the batch size changes);
/// Backward(dY) uses those of the LAST Forward, accumulates every parameter gradient
/// and returns dL/dX. So the call order is Forward, Backward (once), and gradients
/// add up over several Forward/Backward pairs until ZeroGrad.
///
/// Flat parameter order (GetParameters, SetParameters, GetGradients): layer by layer
/// from the input, each layer's W in column-major order, then its b.
template <typename T>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  /// At least two sizes, all positive, giving at most kMaxParameters weights and
  /// biases (counted in 64 bits before anything is allocated; std::invalid_argument
  /// otherwise). Parameters start at zero; call an Init*.
  Mlp(std::vector<int> sizes, Activation hidden_activation);

  /// The most parameters an Mlp holds (2^28: 1 GiB of floats, far inside int).
  static constexpr std::int64_t kMaxParameters = std::int64_t{1} << 28;

  const std::vector<int>& sizes() const { return sizes_; }
  int in_dim() const { return sizes_.front(); }
  int out_dim() const { return sizes_.back(); }
  Activation hidden_activation() const { return hidden_activation_; }
  int num_layers() const { return static_cast<int>(layers_.size()); }
  const Dense<T>& layer(int i) const { return layers_.at(static_cast<std::size_t>(i)); }
  Dense<T>& layer(int i) { return layers_.at(static_cast<std::size_t>(i)); }
  int num_parameters() const;

  /// Orthogonal init (Dense::InitOrthogonal) of every layer from `rng`, input layer
  /// first: hidden layers with `hidden_gain`, the output layer with `output_gain`
  /// (the PPO convention is sqrt(2) and 0.01 for a policy head, 1 for a value head).
  /// Biases are zero.
  void InitOrthogonal(std::mt19937_64& rng, double hidden_gain, double output_gain);

  /// Xavier-uniform init (Dense::InitXavierUniform) of every layer with `gain`.
  void InitXavierUniform(std::mt19937_64& rng, double gain = 1.0);

  /// The output (out x n) for a batch x (in x n). The reference stays valid until the
  /// next Forward; the activations are kept for Backward.
  const Matrix& Forward(const Eigen::Ref<const Matrix>& x);

  /// Columns per block of Infer.
  static constexpr int kInferenceBlock = 16;
  /// Infer's buffers, reused between calls (one per thread).
  struct InferenceWorkspace {
    std::vector<Matrix> blocks;  ///< the input block, then every layer's output
  };

  /// The output (out x n, into *y) for a batch x (in x n), computed block by block on
  /// exactly kInferenceBlock columns at a time (the last block padded with zero
  /// columns). Each GEMM then has one shape, so a column's output depends on that
  /// column alone: not on n, its position or the other columns (one GEMM over the
  /// whole batch rounds its remainder columns, beyond the last full panel, another
  /// way). What acting uses, so that an episode's actions are the same in a batch of
  /// any width, on any process, or one at a time. Const: thread-safe with one
  /// workspace per thread; keeps nothing for Backward. Throws std::invalid_argument on shapes.
  void Infer(const Eigen::Ref<const Matrix>& x, InferenceWorkspace* w, Matrix* y) const;

  /// Given dL/dY (out x n, n as in the last Forward), accumulates all parameter
  /// gradients and returns dL/dX (in x n), valid until the next Backward. Throws
  /// std::logic_error without a preceding Forward, std::invalid_argument on shapes.
  const Matrix& Backward(const Eigen::Ref<const Matrix>& dy);

  /// As Backward, but without dL/dX (the first layer's input gradient is not
  /// computed): what training needs.
  void AccumulateGradients(const Eigen::Ref<const Matrix>& dy);

  /// All gradients = 0.
  void ZeroGrad();

  /// The parameters as one vector (resized to num_parameters()).
  void GetParameters(Vector* out) const;
  /// Sets the parameters from one vector of num_parameters() entries.
  void SetParameters(const Vector& flat);
  /// The accumulated gradients as one vector, in the parameters' order.
  void GetGradients(Vector* out) const;
  /// Sets the gradients from one vector (e.g. after averaging them across processes).
  void SetGradients(const Vector& flat);

  /// Writes sizes, activation and parameters (not gradients) as text:
  ///   safedock-mlp <version=1>
  ///   activation <name>
  ///   sizes <count> <s0> <s1> ...
  ///   parameters <count>
  ///   <one hexadecimal floating-point number per line (std::to_chars hex): exact>
  ///   end
  void Write(std::ostream& os) const;

  /// Reads what Write wrote (numbers are rounded to T). Throws std::runtime_error naming the problem for a wrong
  /// header or version, bad sizes or numbers, and "truncated" for a stream that ends
  /// early.
  static Mlp Read(std::istream& is);

 private:
  std::vector<int> sizes_;
  Activation hidden_activation_;
  std::vector<Dense<T>> layers_;
  // activations_[0] is the input, activations_[l + 1] the output of layer l (after
  // its activation for hidden layers). grads_[l] is dL/d activations_[l].
  std::vector<Matrix> activations_;
  std::vector<Matrix> grads_;
  bool has_forward_ = false;

  void BackwardLayers(const Eigen::Ref<const Matrix>& dy, bool input_gradient);
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace safedock::nn
