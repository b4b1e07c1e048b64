#pragma once
/// @file
/// SatellitePlant: the free-floating satellite with a two-link arm as a block.

#include <array>
#include <string>

#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// The 9-DOF satellite of docs/model.md as a LeafSystem.
/// - input "u" (9): body force in B [N], body torque in B [N m], commanded joint
///   accelerations [rad/s^2];
/// - continuous state (18): q = (x, y, z, phi, theta, psi, theta1, psi1, theta2)
///   [m, rad] then qdot;
/// - outputs "state" (18), "y" (9) = q and "y_dot" (9) = qdot, none of which
///   depends directly on u.
class SatellitePlant final : public LeafSystem {
 public:
  /// A plant with `parameters` (validated; throws std::invalid_argument naming the
  /// bad field).
  explicit SatellitePlant(const SatelliteParameters& parameters = SatelliteParameters{},
                          std::string name = "satellite");

  /// The physics behind the block (mass matrix, momenta, kinematics, ...).
  const SatelliteDynamics& dynamics() const { return dynamics_; }

  /// Names of the 18 state entries, for CSV headers: x, ..., theta2, x_dot, ..., theta2_dot.
  static const std::array<std::string, 18>& StateNames();
  /// Names of the 9 inputs: u1, ..., u9.
  static const std::array<std::string, 9>& InputNames();

 protected:
  void DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const override;

 private:
  SatelliteDynamics dynamics_;
  const InputPort* u_;
};

}  // namespace safedock
