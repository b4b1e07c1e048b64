#pragma once
/// @file
/// Saturation: clamps its input element-wise.

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Output "y" = min(max(u, lower), upper), element-wise, for input "u".
class Saturation final : public LeafSystem {
 public:
  /// Limits `lower` <= `upper` (same size; infinities allowed).
  Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, std::string name = "");

 private:
  Eigen::VectorXd lower_, upper_;
};

}  // namespace safedock
