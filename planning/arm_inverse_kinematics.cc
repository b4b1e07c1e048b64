#include "safedock/planning/arm_inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "safedock/systems/satellite/rotations.h"

namespace safedock {

namespace {

double Wrap(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a;
}

}  // namespace

std::vector<Eigen::Vector3d> ArmInverseKinematics(const SatelliteDynamics& dynamics,
                                                  const Eigen::Matrix<double, 6, 1>& body_pose,
                                                  const Eigen::Vector3d& tip) {
  const SatelliteParameters& p = dynamics.parameters();
  const Eigen::Matrix3d rb = EulerRotation(body_pose[3], body_pose[4], body_pose[5]);
  const Eigen::Vector3d r = rb.transpose() * (tip - body_pose.head<3>()) - p.shoulder;
  const double l1 = p.link1_length, l2 = p.link2_length;
  const double d = r.norm();
  std::vector<Eigen::Vector3d> out;
  const double c2 = (d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(std::abs(c2) <= 1.0 + 1e-12)) return out;
  const double theta2_abs = std::acos(std::clamp(c2, -1.0, 1.0));
  const double horizontal = std::hypot(r.x(), r.y());
  const double azimuth = std::atan2(r.y(), r.x());
  for (int branch = 0; branch < 2; ++branch) {
    const double psi1 = branch == 0 ? azimuth : azimuth + std::numbers::pi;
    const double rho = branch == 0 ? horizontal : -horizontal;
    for (double theta2 : {theta2_abs, -theta2_abs}) {
      const double theta1 = std::atan2(r.z(), rho) - std::atan2(l2 * std::sin(theta2), l1 + l2 * std::cos(theta2));
      const Eigen::Vector3d q2(Wrap(theta1), Wrap(psi1), Wrap(theta2));
      Vector9d q;
      q << body_pose, q2;
      if ((dynamics.TipPosition(q) - tip).norm() > 1e-9) continue;
      bool duplicate = false;
      for (const auto& s : out) duplicate = duplicate || (s - q2).norm() < 1e-12;
      if (!duplicate) out.push_back(q2);
    }
  }
  return out;
}

}  // namespace safedock
