#pragma once

/// @file
/// Rigid-body dynamics of the free-floating satellite with a two-link arm, as
/// pure Eigen functions (no framework dependency). The model and every
/// convention are documented in docs/model.md.
///
/// Coordinates q = (x, y, z, phi, theta, psi, theta1, psi1, theta2):
/// body centre of mass in N [m], Z-Y-X Euler angles of the body [rad], arm
/// joints [rad]. Input u = (force on the body in B [N], torque on the body in B
/// [N m], commanded joint accelerations [rad/s^2]). Every method is const,
/// allocation-free and thread-safe; the Euler-angle parametrization is singular
/// at theta = +-pi/2, where results are not finite.

#include <Eigen/Core>

#include "safedock/systems/satellite/satellite_parameters.h"

namespace safedock {

/// Generalized coordinates, velocities, accelerations or inputs (9 entries).
using Vector9d = Eigen::Matrix<double, 9, 1>;
/// 9 x 9 matrix (mass matrix, input matrix).
using Matrix9d = Eigen::Matrix<double, 9, 9>;
/// 6-vector of the body's coordinates (x, y, z, phi, theta, psi) or of a body wrench.
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// 6 x 6 matrix (M11, g^T).
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A capsule: the segment from `a` to `b` [m, in N] swept by a sphere of `radius` [m].
struct Capsule {
  /// First end point of the axis [m], in N.
  Eigen::Vector3d a;
  /// Second end point of the axis [m], in N.
  Eigen::Vector3d b;
  /// Radius [m].
  double radius;
};

/// Poses of the three bodies and the arm's characteristic points, all in the
/// inertial frame N. Rotations map a body's own-frame components to N.
struct SatelliteKinematics {
  /// R_B = Rz(psi) Ry(theta) Rx(phi): body frame B to N.
  Eigen::Matrix3d body_rotation;
  /// Body centre of mass (x, y, z) [m].
  Eigen::Vector3d body_position;
  /// Link 1 frame to N: R_B Rz(psi1) Ry(-theta1); its x axis is the link axis.
  Eigen::Matrix3d link1_rotation;
  /// Link 1 centre of mass (mid-point of shoulder and elbow) [m].
  Eigen::Vector3d link1_position;
  /// Link 2 frame to N: link1_rotation Ry(-theta2); its x axis is the link axis.
  Eigen::Matrix3d link2_rotation;
  /// Link 2 centre of mass (mid-point of elbow and tip) [m].
  Eigen::Vector3d link2_position;
  /// Shoulder joint S [m].
  Eigen::Vector3d shoulder;
  /// Elbow joint [m].
  Eigen::Vector3d elbow;
  /// Gripper tip (end of link 2) [m].
  Eigen::Vector3d tip;
  /// Collision capsule of link 1: shoulder to elbow, radius link_radius.
  Capsule link1_capsule;
  /// Collision capsule of link 2: elbow to tip, radius link_radius.
  Capsule link2_capsule;
};

/// The plant's physics: mass matrix, bias, accelerations under prescribed joint
/// accelerations, input matrix, momenta and kinematics. Immutable after
/// construction (no mutable state), hence safe to share between threads.
class SatelliteDynamics {
 public:
  /// Builds the model; throws std::invalid_argument if `parameters.Validate()` does.
  explicit SatelliteDynamics(const SatelliteParameters& parameters = SatelliteParameters{});

  /// The parameters this model was built from.
  const SatelliteParameters& parameters() const { return parameters_; }

  /// Total mass of body and links [kg].
  double TotalMass() const { return total_mass_; }

  /// Mass matrix M(q) [kg, kg m, kg m^2 blocks] by the projection method,
  /// M = sum_i m_i J_i^T J_i + J_iw^T I_i J_iw, with J_i = d r_i / d q (r_i in N)
  /// and J_iw = d omega_i / d qdot (omega_i in body i's own frame).
  Matrix9d MassMatrix(const Vector9d& q) const;

  /// Bias k(q, qdot): Coriolis, centrifugal and gyroscopic generalized forces,
  /// such that M(q) qddot + k(q, qdot) = Q.
  Vector9d Bias(const Vector9d& q, const Vector9d& qdot) const;

  /// The plant's accelerations yddot = qddot under input u:
  /// qddot1 = M11^-1 (-k1 + g^T u1..6 - M12 u7..9), qddot2 = u7..9.
  /// Hot path (a Newton-Euler formulation in body-frame quasi-velocities, see
  /// the .cc); agrees with MassMatrix/Bias to rounding.
  Vector9d Acceleration(const Vector9d& q, const Vector9d& qdot, const Vector9d& u) const;

  /// Input matrix B(q) [mixed units] with yddot = F(q, qdot) + B(q) u:
  /// [[M11^-1 g^T, -M11^-1 M12], [0, I3]].
  Matrix9d InputMatrix(const Vector9d& q) const;

  /// g(q)^T = blockdiag(R_B, E(phi, theta)^T): maps the body wrench u1..6 (in B)
  /// to the generalized forces Q1 of the body coordinates.
  Matrix6d InputGain(const Vector9d& q) const;

  /// The first six rows of the mass matrix split as M11 [6x6] and M12 [6x3]
  /// (either pointer may be null). Cheaper than MassMatrix: uses
  /// M11 = g(q)^T M_nu g(q) and M12 = g(q)^T M_nu2, see BodyFrameMass.
  void BodyMassBlocks(const Vector9d& q, Matrix6d* m11, Eigen::Matrix<double, 6, 3>* m12) const;

  /// Inertia of the system for the body-frame quasi-velocities
  /// nu = (v_B, omega_B) = g(q) q1dot, where g(q) = blockdiag(R_B^T, E) is the
  /// transpose of InputGain(q). The kinetic energy is
  /// (nu^T M_nu nu + 2 nu^T M_nu2 q2dot + q2dot^T M22 q2dot) / 2 with
  /// M_nu = [[m I, -[c]x], [[c]x, I_O]] (m total mass [kg], c first mass moment
  /// about the body CoM [kg m], I_O composite inertia about the body CoM
  /// [kg m^2], all in B) and M_nu2 [6x3] the arm coupling. Both depend only on
  /// q2 = (theta1, psi1, theta2). Either pointer may be null.
  void BodyFrameMass(const Eigen::Vector3d& q2, Matrix6d* m_nu,
                     Eigen::Matrix<double, 6, 3>* m_nu2) const;

  /// Total linear momentum sum_i m_i r_i_dot [kg m/s], in N.
  Eigen::Vector3d LinearMomentum(const Vector9d& q, const Vector9d& qdot) const;

  /// Total angular momentum about N's origin,
  /// sum_i (r_i x m_i r_i_dot + R_i I_i omega_i) [kg m^2/s], in N.
  Eigen::Vector3d AngularMomentum(const Vector9d& q, const Vector9d& qdot) const;

  /// Kinetic energy sum_i (m_i |r_i_dot|^2 + omega_i^T I_i omega_i) / 2 [J],
  /// computed from the bodies' velocities (not from the mass matrix).
  double KineticEnergy(const Vector9d& q, const Vector9d& qdot) const;

  /// System centre of mass [m], in N.
  Eigen::Vector3d CenterOfMass(const Vector9d& q) const;

  /// Poses of the bodies, joints, tip and link capsules, in N.
  SatelliteKinematics ForwardKinematics(const Vector9d& q) const;

  /// Gripper tip position [m], in N.
  Eigen::Vector3d TipPosition(const Vector9d& q) const;

  /// Inertia tensor of the body about its centre of mass, in B [kg m^2].
  Eigen::Matrix3d BodyInertia() const;
  /// Inertia tensor of link 1 about its centre of mass, in its own frame [kg m^2].
  Eigen::Matrix3d Link1Inertia() const;
  /// Inertia tensor of link 2 about its centre of mass, in its own frame [kg m^2].
  Eigen::Matrix3d Link2Inertia() const;

 private:
  SatelliteParameters parameters_;
  double total_mass_;
  // Principal moments of the body box about its CoM, in B [kg m^2].
  Eigen::Vector3d body_inertia_;
  // Axial (local x) and transverse moments of the link cylinders [kg m^2].
  double link1_axial_;
  double link1_transverse_;
  double link2_axial_;
  double link2_transverse_;
};

}  // namespace safedock
