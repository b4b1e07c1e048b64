#pragma once
/// @file
/// GymPendulum: Gymnasium's Pendulum-v1 as a discrete-time block, for validating
/// the learning code against published results.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Gymnasium's constants for Pendulum-v1 (SI units; dt in seconds).
struct GymPendulumParameters {
  double g = 10.0, m = 1.0, l = 1.0, dt = 0.05, max_speed = 8.0, max_torque = 2.0;
};

/// Gymnasium's Pendulum-v1: a pendulum of mass m and length l under gravity g,
/// torque u in [-max_torque, max_torque], stepped every dt by semi-implicit Euler:
///   theta_dot' = clip(theta_dot + (3 g / (2 l) sin(theta) + 3 / (m l^2) u) dt, -max_speed, max_speed)
///   theta'     = theta + theta_dot' dt
/// (theta = 0 is upright). Discrete state (theta [rad], theta_dot [rad/s]); input
/// "u" (1) [N m], clipped; outputs "observation" = (cos theta, sin theta, theta_dot)
/// and "reward" = -(wrap(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2) for the current
/// state and input (wrap to [-pi, pi)), as Gymnasium rewards the step taken from it.
class GymPendulum final : public LeafSystem {
 public:
  /// A pendulum with `parameters` (all > 0) whose updates happen at
  /// t = first_update + k dt (first_update >= 0 [s]). An environment that holds the
  /// action over [k dt, (k + 1) dt) uses first_update = dt, so the update at the end
  /// of each step applies that step's action.
  explicit GymPendulum(const GymPendulumParameters& parameters = GymPendulumParameters{},
                       std::string name = "pendulum", double first_update = 0.0);
  /// The constants.
  const GymPendulumParameters& parameters() const { return p_; }
  /// theta wrapped to [-pi, pi).
  static double WrapAngle(double theta);

 private:
  double ClippedInput(const Context& context) const;
  GymPendulumParameters p_;
};

}  // namespace safedock
