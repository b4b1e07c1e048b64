#pragma once
/// @file
/// RunningMeanStd: observation normalisation with running statistics.

#include <cstdint>
#include <iosfwd>

#include <Eigen/Core>

namespace safedock::rl {

/// Element-wise running mean and variance of vectors of one size, updated by batches
/// (Chan et al.'s parallel combination, exact for any batch split), and the
/// normalisation clip((x - mean) / sqrt(var + epsilon), -clip, clip).
class RunningMeanStd {
 public:
  /// Statistics of vectors of `size` elements; `epsilon` > 0 keeps the scale finite,
  /// `clip` > 0 bounds the normalised values.
  explicit RunningMeanStd(int size, double epsilon = 1e-8, double clip = 10.0);

  /// Adds a batch: one sample per column of `samples` (size x n, n >= 1).
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& samples);
  /// The normalised `x` (size elements) written into `out`.
  void Normalize(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Number of samples seen.
  std::int64_t count() const { return count_; }
  /// Mean per element.
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Population variance per element (0 before two samples).
  const Eigen::VectorXd& variance() const { return variance_; }

  /// Writes the statistics exactly (versioned text, hexadecimal doubles).
  void Write(std::ostream& os) const;
  /// Reads what Write wrote; throws std::runtime_error on a truncated or foreign stream.
  static RunningMeanStd Read(std::istream& is);

 private:
  double epsilon_, clip_;
  std::int64_t count_ = 0;
  Eigen::VectorXd mean_, variance_;
};

}  // namespace safedock::rl
