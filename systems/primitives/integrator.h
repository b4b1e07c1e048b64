#pragma once
/// @file
/// Integrator: x' = u, y = x.

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Continuous state x with x' = u (input "u"); output "y" = x.
class Integrator final : public LeafSystem {
 public:
  /// An integrator of `size` elements starting at zero.
  explicit Integrator(int size, std::string name = "");
  /// An integrator starting at `initial`.
  explicit Integrator(const Eigen::VectorXd& initial, std::string name = "");

 protected:
  void DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const override;
};

}  // namespace safedock
