#pragma once
/// @file
/// Adam: the Adam optimizer over one flat parameter vector, with optional
/// global-norm gradient clipping.

#include <cstdint>
#include <iosfwd>

#include <Eigen/Core>

namespace safedock::nn {

/// Adam's hyperparameters (defaults as PyTorch / RLlib, lr as common for PPO).
struct AdamOptions {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  /// Clip the gradient to global L2 norm <= max_grad_norm before the update;
  /// <= 0 (the default) disables clipping.
  double max_grad_norm = 0.0;
};

/// Adam (Kingma & Ba) with bias-corrected moments, exactly as torch.optim.Adam:
///
///   t <- t + 1
///   g <- clip(g)                       (if max_grad_norm > 0; see ClipByGlobalNorm)
///   m <- beta1 m + (1 - beta1) g
///   v <- beta2 v + (1 - beta2) g .* g
///   p <- p - (lr / (1 - beta1^t)) * m ./ (sqrt(v) / sqrt(1 - beta2^t) + eps)
///
/// The state (m, v, t) is exposed for checkpointing and written by Write.
/// Step allocates nothing (it keeps a workspace for the clipped gradient).
/// T is the parameters' scalar (float for training; the moments are kept in T, as
/// PyTorch does); the step runs in the kernels chosen for this CPU.
template <typename T>
class Adam {
 public:
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  /// For `num_parameters` >= 0 parameters; m = v = 0, t = 0. Throws
  /// std::invalid_argument for a negative count or out-of-range options
  /// (lr < 0, betas outside [0, 1), eps < 0).
  explicit Adam(int num_parameters, AdamOptions options = {});

  int num_parameters() const { return static_cast<int>(m_.size()); }
  const AdamOptions& options() const { return options_; }
  /// Changes the learning rate (for schedules); checked as in the constructor.
  void set_learning_rate(double lr);

  /// One update of `params` with gradient `grad` (both num_parameters()). Returns the
  /// gradient's global L2 norm BEFORE clipping (summed in double when clipping, in T
  /// otherwise). `grad` itself is not modified.
  double Step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grad);

  /// Scales `g` in place to norm `max_norm` if its norm exceeds it (factor
  /// max_norm / norm, no epsilon: the clipped norm is max_norm up to rounding; the
  /// norm is summed in double);
  /// a gradient within the bound (or max_norm <= 0) is unchanged. Returns the
  /// norm before clipping.
  static double ClipByGlobalNorm(Eigen::Ref<Vector> g, double max_norm);

  const Vector& first_moment() const { return m_; }
  const Vector& second_moment() const { return v_; }
  std::int64_t step_count() const { return step_; }
  /// Restores a state (sizes must be num_parameters(), v >= 0, step >= 0).
  void SetState(const Vector& m, const Vector& v, std::int64_t step);

  /// Writes options and state as text (format "safedock-adam 1", exact hexadecimal
  /// doubles, like Mlp::Write).
  void Write(std::ostream& os) const;
  /// Reads what Write wrote (numbers rounded to T); throws std::runtime_error naming the problem, with
  /// "truncated" for a stream that ends early. Refused: non-finite options, a negative
  /// step count, moments that are not finite (in T) or second moments < 0, and, if
  /// `expected_parameters` >= 0, a parameter count other than it (before reading the moments).
  static Adam Read(std::istream& is, std::int64_t expected_parameters = -1);

 private:
  AdamOptions options_;
  Vector m_;
  Vector v_;
  Vector clipped_;  // workspace
  std::int64_t step_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace safedock::nn
