#pragma once
/// @file
/// ArmInverseKinematics: closed-form joint angles that put the gripper tip at a point.

#include <vector>

#include <Eigen/Core>

#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// Every (theta1, psi1, theta2) [rad] in [-pi, pi]^3 whose tip is at `tip` (in N [m])
/// for the body at `body_pose` (x, y, z [m], phi, theta, psi [rad]); the
/// conventions of docs/model.md. With r = R_B^T (tip - r_0) - S (in B) and
/// D = |r|: cos(theta2) = (D^2 - l1^2 - l2^2) / (2 l1 l2) (elbow up and down);
/// psi1 = atan2(r_y, r_x) with the in-plane horizontal coordinate +|r_xy|, or
/// psi1 + pi with -|r_xy| (the arm reaching over the shoulder); then
/// theta1 = atan2(r_z, rho) - atan2(l2 sin theta2, l1 + l2 cos theta2).
/// Up to four solutions (duplicates removed, each checked by forward kinematics to
/// 1e-9 m); empty if D is outside [|l1 - l2|, l1 + l2] (unreachable).
std::vector<Eigen::Vector3d> ArmInverseKinematics(const SatelliteDynamics& dynamics,
                                                  const Eigen::Matrix<double, 6, 1>& body_pose,
                                                  const Eigen::Vector3d& tip);

}  // namespace safedock
