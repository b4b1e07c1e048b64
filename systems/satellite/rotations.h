#pragma once

/// @file
/// Elementary rotations, the Z-Y-X Euler rotation of the satellite body and its
/// Euler-rate matrix, as fixed by docs/model.md (and the shared model spec).
/// All angles are in radians; all functions are header-only, allocation-free
/// and thread-safe.

#include <cmath>

#include <Eigen/Core>

namespace safedock {

/// Proper rotation by angle `a` [rad] about the x axis:
/// [[1,0,0],[0,c,-s],[0,s,c]]. Maps rotated-frame components to parent-frame components.
inline Eigen::Matrix3d Rx(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0,
       0.0, c, -s,
       0.0, s, c;
  return r;
}

/// Proper rotation by angle `a` [rad] about the y axis:
/// [[c,0,s],[0,1,0],[-s,0,c]].
inline Eigen::Matrix3d Ry(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0.0, s,
       0.0, 1.0, 0.0,
       -s, 0.0, c;
  return r;
}

/// Proper rotation by angle `a` [rad] about the z axis:
/// [[c,-s,0],[s,c,0],[0,0,1]].
inline Eigen::Matrix3d Rz(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0.0,
       s, c, 0.0,
       0.0, 0.0, 1.0;
  return r;
}

/// Body orientation R_B = Rz(psi) Ry(theta) Rx(phi) for Z-Y-X Euler angles
/// (phi, theta, psi) [rad]. Maps body-frame (B) components to inertial-frame (N)
/// components.
inline Eigen::Matrix3d EulerRotation(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Eigen::Matrix3d r;
  r << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
       sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
       -st, ct * sf, ct * cf;
  return r;
}

/// Euler-rate matrix E(phi, theta) [dimensionless]: the body angular velocity in
/// B is omega_B = E (phi_dot, theta_dot, psi_dot), with
/// E = [[1, 0, -sin(theta)], [0, cos(phi), sin(phi) cos(theta)],
///      [0, -sin(phi), cos(phi) cos(theta)]].
/// det E = cos(theta): singular at theta = +-pi/2.
inline Eigen::Matrix3d EulerRateMatrix(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Matrix3d e;
  e << 1.0, 0.0, -st,
       0.0, cf, sf * ct,
       0.0, -sf, cf * ct;
  return e;
}

/// Closed-form inverse of EulerRateMatrix(phi, theta): maps omega_B to the Euler
/// rates. Precondition: cos(theta) != 0 (otherwise the result is not finite).
inline Eigen::Matrix3d EulerRateMatrixInverse(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double tt = st / ct;
  Eigen::Matrix3d e;
  e << 1.0, sf * tt, cf * tt,
       0.0, cf, -sf,
       0.0, sf / ct, cf / ct;
  return e;
}

/// Skew-symmetric cross-product matrix: Skew(v) w == v.cross(w).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return s;
}

/// Inverse of Skew for the skew-symmetric part of `m`: returns w with
/// Skew(w) == (m - m^T) / 2.
inline Eigen::Vector3d Unskew(const Eigen::Matrix3d& m) {
  return Eigen::Vector3d(0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)),
                         0.5 * (m(1, 0) - m(0, 1)));
}

}  // namespace safedock
