#pragma once
/// @file
/// Gain: y = k .* u.

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "y" = k .* u (element-wise) for input "u".
class Gain final : public LeafSystem {
 public:
  /// The same gain `k` on each of `size` elements.
  Gain(double k, int size, std::string name = "");
  /// Element-wise gains `k`.
  explicit Gain(const Eigen::VectorXd& k, std::string name = "");
  /// The gains.
  const Eigen::VectorXd& k() const { return k_; }

 private:
  Eigen::VectorXd k_;
};

}  // namespace safedock
