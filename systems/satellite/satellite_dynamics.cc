#include "safedock/systems/satellite/satellite_dynamics.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "safedock/systems/satellite/rotations.h"

// Two formulations of the same model live here (docs/model.md, section 9):
//
// * The reference, literally the projection method: explicit 3x9 Jacobians
//   J_i = d r_i/d q (in N) and J_iw = d omega_i/d qdot (own frame) of the three
//   bodies, M = sum m_i J_i^T J_i + J_iw^T I_i J_iw and
//   k = sum m_i J_i^T (Jdot_i qdot) + J_iw^T (I_i Jdot_iw qdot + omega_i x I_i omega_i)
//   with analytic velocity-product terms. Used by MassMatrix() and Bias().
//
// * The hot path, Acceleration(): the same equations written in the body-frame
//   quasi-velocities nu = (v_B, omega_B) = G q1dot, G = blockdiag(R_B^T, E)
//   (G is the seed's g: G^T = g^T = InputGain). Then M11 = G^T M_nu(q2) G, M12 = G^T M_nu2(q2) and
//   k1 = G^T (M_nu Gdot q1dot + c_nu), and the first six rows
//   M11 qddot1 = g^T u1..6 - k1 - M12 u7..9 become, after cancelling G^T,
//   the Newton-Euler balance of the whole system about the body's CoM in B:
//       M_nu nudot = u1..6 - c_nu - M_nu2 u7..9,
//       qddot1 = G^-1 (nudot - Gdot q1dot).
//   M_nu = [[m I, -[c]x], [[c]x, I_O]] is the locked system's spatial inertia
//   about the body CoM (c = first mass moment, I_O the composite inertia), so
//   only 3-vectors are formed (no 9x9 or 3x9 products) and M_nu is eliminated
//   blockwise down to one 3x3 Cholesky solve. Measured (Release, this
//   machine): ~260-300 ns per call, against ~360 ns with a 6x6 LLT of M_nu and
//   ~1 us when M11, M12, k1 are assembled from the Jacobians (docs/model.md).
//   An O(n) recursive Newton-Euler algorithm buys nothing more for three
//   bodies on a floating base: this is its unrolled form.

namespace safedock {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Everything that depends on q only (trigonometry and arm geometry in B).
struct Geometry {
  Matrix3d R;  // R_B: B -> N
  double sf, cf, st, ct;  // sin/cos of phi and theta
  double s1, c1;          // sin/cos of theta1
  double s12, c12;        // sin/cos of theta1 + theta2
  Vector3d a;    // Rz(psi1) e_y: azimuth tangent, the (negative) elevation axis
  Vector3d b;    // Rz(psi1) e_x: horizontal direction of the arm
  Vector3d d1;   // link 1 axis (x of link 1) in B
  Vector3d e1;   // d d1 / d theta1 (z of link 1) in B
  Vector3d d2;   // link 2 axis in B
  Vector3d e12;  // d d2 / d theta1 = d d2 / d theta2 (z of link 2) in B
  Vector3d p1;   // link 1 CoM relative to body CoM, in B
  Vector3d p2;   // link 2 CoM relative to body CoM, in B
  Vector3d elbow;  // elbow relative to body CoM, in B
};

Geometry ComputeGeometry(const SatelliteParameters& prm, const Vector9d& q) {
  Geometry g;
  const double sf = std::sin(q(3)), cf = std::cos(q(3));
  const double st = std::sin(q(4)), ct = std::cos(q(4));
  const double sp = std::sin(q(5)), cp = std::cos(q(5));
  g.sf = sf;
  g.cf = cf;
  g.st = st;
  g.ct = ct;
  g.R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
         sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
         -st, ct * sf, ct * cf;
  g.s1 = std::sin(q(6));
  g.c1 = std::cos(q(6));
  const double ss = std::sin(q(7)), cs = std::cos(q(7));
  g.s12 = std::sin(q(6) + q(8));
  g.c12 = std::cos(q(6) + q(8));
  g.a = Vector3d(-ss, cs, 0.0);
  g.b = Vector3d(cs, ss, 0.0);
  const Vector3d ez = Vector3d::UnitZ();
  g.d1 = g.c1 * g.b + g.s1 * ez;
  g.e1 = -g.s1 * g.b + g.c1 * ez;
  g.d2 = g.c12 * g.b + g.s12 * ez;
  g.e12 = -g.s12 * g.b + g.c12 * ez;
  g.elbow = prm.shoulder + prm.link1_length * g.d1;
  g.p1 = prm.shoulder + (0.5 * prm.link1_length) * g.d1;
  g.p2 = g.elbow + (0.5 * prm.link2_length) * g.d2;
  return g;
}

Matrix3d EulerRate(const Geometry& g) {
  Matrix3d e;
  e << 1.0, 0.0, -g.st,
       0.0, g.cf, g.sf * g.ct,
       0.0, -g.sf, g.cf * g.ct;
  return e;
}

// Closed-form E^-1 applied to w.
Vector3d EulerRateInverseTimes(const Geometry& g, const Vector3d& w) {
  const double x3 = (g.sf * w.y() + g.cf * w.z()) / g.ct;
  return Vector3d(w.x() + g.st * x3, g.cf * w.y() - g.sf * w.z(), x3);
}

Matrix3d EulerRateInverse(const Geometry& g) {
  const double tt = g.st / g.ct;
  Matrix3d e;
  e << 1.0, g.sf * tt, g.cf * tt,
       0.0, g.cf, -g.sf,
       0.0, g.sf / g.ct, g.cf / g.ct;
  return e;
}

// Edot(phi, theta) * etadot: the velocity-product part of the body's angular
// acceleration in B (omegadot_B = E etaddot + beta).
Vector3d EulerRateDotTimes(const Geometry& g, const Vector3d& etadot) {
  const double fd = etadot.x(), td = etadot.y(), pd = etadot.z();
  return Vector3d(-g.ct * td * pd,
                  -g.sf * fd * td + (g.cf * g.ct * fd - g.sf * g.st * td) * pd,
                  -g.cf * fd * td + (-g.sf * g.ct * fd - g.cf * g.st * td) * pd);
}

// Inertia of an axisymmetric link (moments: axial about its axis d, transverse)
// applied to w, everything in B: (It I + (Ia - It) d d^T) w.
inline Vector3d LinkInertiaTimes(double axial, double transverse, const Vector3d& d,
                                 const Vector3d& w) {
  return transverse * w + ((axial - transverse) * d.dot(w)) * d;
}

// -[p]x^2 = |p|^2 I - p p^T, times the mass: the parallel-axis (Steiner) term.
inline Matrix3d Steiner(double m, const Vector3d& p) {
  return m * (p.squaredNorm() * Matrix3d::Identity() - p * p.transpose());
}

}  // namespace

SatelliteDynamics::SatelliteDynamics(const SatelliteParameters& parameters)
    : parameters_(parameters) {
  parameters_.Validate();
  const SatelliteParameters& p = parameters_;
  total_mass_ = p.body_mass + p.link1_mass + p.link2_mass;
  const double l2 = p.body_length * p.body_length;
  const double b2 = p.body_width * p.body_width;
  const double h2 = p.body_height * p.body_height;
  body_inertia_ = Vector3d(p.body_mass * (b2 + h2) / 12.0, p.body_mass * (l2 + h2) / 12.0,
                           p.body_mass * (l2 + b2) / 12.0);
  const double r2 = p.link_radius * p.link_radius;
  link1_axial_ = 0.5 * p.link1_mass * r2;
  link1_transverse_ = p.link1_mass * (3.0 * r2 + p.link1_length * p.link1_length) / 12.0;
  link2_axial_ = 0.5 * p.link2_mass * r2;
  link2_transverse_ = p.link2_mass * (3.0 * r2 + p.link2_length * p.link2_length) / 12.0;
}

Eigen::Matrix3d SatelliteDynamics::BodyInertia() const { return body_inertia_.asDiagonal(); }

Eigen::Matrix3d SatelliteDynamics::Link1Inertia() const {
  return Vector3d(link1_axial_, link1_transverse_, link1_transverse_).asDiagonal();
}

Eigen::Matrix3d SatelliteDynamics::Link2Inertia() const {
  return Vector3d(link2_axial_, link2_transverse_, link2_transverse_).asDiagonal();
}

// ---------------------------------------------------------------------------
// Reference formulation: explicit Jacobians (projection method).

Matrix9d SatelliteDynamics::MassMatrix(const Vector9d& q) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  const Matrix3d E = EulerRate(g);
  const double h1 = 0.5 * prm.link1_length;
  const double l1 = prm.link1_length;
  const double h2 = 0.5 * prm.link2_length;

  // d p_i / d q2 in B.
  Matrix3d P1, P2;
  P1.col(0) = h1 * g.e1;
  P1.col(1) = (h1 * g.c1) * g.a;
  P1.col(2).setZero();
  P2.col(0) = l1 * g.e1 + h2 * g.e12;
  P2.col(1) = (l1 * g.c1 + h2 * g.c12) * g.a;
  P2.col(2) = h2 * g.e12;
  // Link frames relative to B (columns: link x, y, z axes in B).
  Matrix3d A1, A2;
  A1 << g.d1, g.a, g.e1;
  A2 << g.d2, g.a, g.e12;
  // d omega_i(local) / d q2dot.
  Matrix3d W1, W2;
  W1 << 0.0, g.s1, 0.0, -1.0, 0.0, 0.0, 0.0, g.c1, 0.0;
  W2 << 0.0, g.s12, 0.0, -1.0, 0.0, -1.0, 0.0, g.c12, 0.0;

  // The Jacobians are J_0 = [I, 0, 0], J_0w = [0, E, 0] for the body and
  // J_i = [I, X_i, Y_i], J_iw = [0, Z_i, W_i] for link i, with
  // X_i = -R_B [p_i]x E, Y_i = R_B P_i, Z_i = A_i^T E (column blocks: body
  // position, Euler angles, arm joints). The sums m_i J_i^T J_i + J_iw^T I_i J_iw
  // are formed block by block, skipping the structural zeros.
  const Matrix3d X1 = -g.R * Skew(g.p1) * E;
  const Matrix3d X2 = -g.R * Skew(g.p2) * E;
  const Matrix3d Y1 = g.R * P1;
  const Matrix3d Y2 = g.R * P2;
  const Matrix3d Z1 = A1.transpose() * E;
  const Matrix3d Z2 = A2.transpose() * E;
  const Eigen::DiagonalMatrix<double, 3> I0(body_inertia_);
  const Eigen::DiagonalMatrix<double, 3> I1(link1_axial_, link1_transverse_, link1_transverse_);
  const Eigen::DiagonalMatrix<double, 3> I2(link2_axial_, link2_transverse_, link2_transverse_);
  const double m1 = prm.link1_mass, m2 = prm.link2_mass;

  Matrix9d M;
  M.block<3, 3>(0, 0) = total_mass_ * Matrix3d::Identity();
  M.block<3, 3>(0, 3) = m1 * X1 + m2 * X2;
  M.block<3, 3>(0, 6) = m1 * Y1 + m2 * Y2;
  Matrix3d m33 = E.transpose() * I0 * E;
  m33.noalias() += m1 * X1.transpose() * X1 + m2 * X2.transpose() * X2;
  m33.noalias() += Z1.transpose() * I1 * Z1 + Z2.transpose() * I2 * Z2;
  M.block<3, 3>(3, 3) = m33;
  Matrix3d m36 = m1 * X1.transpose() * Y1;
  m36.noalias() += m2 * X2.transpose() * Y2;
  m36.noalias() += Z1.transpose() * I1 * W1 + Z2.transpose() * I2 * W2;
  M.block<3, 3>(3, 6) = m36;
  Matrix3d m66 = m1 * Y1.transpose() * Y1;
  m66.noalias() += m2 * Y2.transpose() * Y2;
  m66.noalias() += W1.transpose() * I1 * W1 + W2.transpose() * I2 * W2;
  M.block<3, 3>(6, 6) = m66;
  M.block<3, 3>(3, 0) = M.block<3, 3>(0, 3).transpose();
  M.block<3, 3>(6, 0) = M.block<3, 3>(0, 6).transpose();
  M.block<3, 3>(6, 3) = m36.transpose();
  return M;
}

Vector9d SatelliteDynamics::Bias(const Vector9d& q, const Vector9d& qdot) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  const Matrix3d E = EulerRate(g);
  const double h1 = 0.5 * prm.link1_length;
  const double l1 = prm.link1_length;
  const double h2 = 0.5 * prm.link2_length;
  const Vector3d ez = Vector3d::UnitZ();

  const Vector3d etadot = qdot.segment<3>(3);
  const double t1d = qdot(6), sd = qdot(7), t12d = qdot(6) + qdot(8);
  const Vector3d w = E * etadot;                     // omega_B in B
  const Vector3d beta = EulerRateDotTimes(g, etadot);  // Edot etadot
  const Vector3d wrel1 = sd * ez - t1d * g.a;        // link 1 relative to B, in B
  const Vector3d wrel2 = sd * ez - t12d * g.a;
  const Vector3d d1dot = t1d * g.e1 + (sd * g.c1) * g.a;
  const Vector3d d2dot = t12d * g.e12 + (sd * g.c12) * g.a;
  const Vector3d d1dd = -(t1d * t1d) * g.d1 - (2.0 * g.s1 * t1d * sd) * g.a - (g.c1 * sd * sd) * g.b;
  const Vector3d d2dd =
      -(t12d * t12d) * g.d2 - (2.0 * g.s12 * t12d * sd) * g.a - (g.c12 * sd * sd) * g.b;
  const Vector3d pdot1 = h1 * d1dot;
  const Vector3d pdot2 = l1 * d1dot + h2 * d2dot;
  const Vector3d pdd1 = h1 * d1dd;
  const Vector3d pdd2 = l1 * d1dd + h2 * d2dd;

  // Velocity-product accelerations: translational in N, angular in own frames.
  const Vector3d acc1 = g.R * (beta.cross(g.p1) + w.cross(w.cross(g.p1)) + 2.0 * w.cross(pdot1) + pdd1);
  const Vector3d acc2 = g.R * (beta.cross(g.p2) + w.cross(w.cross(g.p2)) + 2.0 * w.cross(pdot2) + pdd2);
  Matrix3d A1, A2;
  A1 << g.d1, g.a, g.e1;
  A2 << g.d2, g.a, g.e12;
  const Vector3d alpha1 = A1.transpose() * (beta + w.cross(wrel1) + (t1d * sd) * g.b);
  const Vector3d alpha2 = A2.transpose() * (beta + w.cross(wrel2) + (t12d * sd) * g.b);
  const Vector3d om1 = A1.transpose() * (w + wrel1);
  const Vector3d om2 = A2.transpose() * (w + wrel2);

  const Vector3d I0 = body_inertia_;
  const Vector3d I1(link1_axial_, link1_transverse_, link1_transverse_);
  const Vector3d I2(link2_axial_, link2_transverse_, link2_transverse_);
  // Rotational inertial forces in own frames: I alpha_vp + omega x I omega.
  const Vector3d rot0 = I0.cwiseProduct(beta) + w.cross(I0.cwiseProduct(w));
  const Vector3d rot1 = I1.cwiseProduct(alpha1) + om1.cross(I1.cwiseProduct(om1));
  const Vector3d rot2 = I2.cwiseProduct(alpha2) + om2.cross(I2.cwiseProduct(om2));
  const Vector3d lin1 = prm.link1_mass * acc1;
  const Vector3d lin2 = prm.link2_mass * acc2;

  // k = sum J_i^T lin_i + J_iw^T rot_i, column blocks of the Jacobians as in MassMatrix.
  Vector9d k;
  k.segment<3>(0) = lin1 + lin2;
  const Vector3d lin1B = g.R.transpose() * lin1;
  const Vector3d lin2B = g.R.transpose() * lin2;
  // (-R [p]x E)^T l = E^T [p]x R^T l = E^T (p x R^T l)
  k.segment<3>(3) = E.transpose() * (rot0 + g.p1.cross(lin1B) + g.p2.cross(lin2B) + A1 * rot1 + A2 * rot2);
  // (R P_i)^T lin_i + W_i^T rot_i
  k(6) = h1 * g.e1.dot(lin1B) + (l1 * g.e1 + h2 * g.e12).dot(lin2B) - rot1.y() - rot2.y();
  k(7) = (h1 * g.c1) * g.a.dot(lin1B) + (l1 * g.c1 + h2 * g.c12) * g.a.dot(lin2B) +
         g.s1 * rot1.x() + g.c1 * rot1.z() + g.s12 * rot2.x() + g.c12 * rot2.z();
  k(8) = h2 * g.e12.dot(lin2B) - rot2.y();
  return k;
}

// ---------------------------------------------------------------------------
// Body-frame formulation (hot path and 6-row blocks).

namespace {

// M_nu(q2) = [[m I, -[c]x], [[c]x, I_O]]: the locked system's inertia for the
// body-frame quasi-velocities (v_B, omega_B), about the body's CoM, in B.
struct BodyFrameInertia {
  Vector3d c;   // first mass moment sum m_i p_i
  Matrix3d IO;  // composite inertia about the body's CoM
};

BodyFrameInertia ComputeBodyFrameInertia(const Geometry& g, const SatelliteParameters& prm,
                                         const Vector3d& body_inertia, double ia1, double it1,
                                         double ia2, double it2) {
  BodyFrameInertia r;
  r.c = prm.link1_mass * g.p1 + prm.link2_mass * g.p2;
  r.IO = Matrix3d(body_inertia.asDiagonal());
  r.IO.diagonal().array() += it1 + it2;
  r.IO.noalias() += (ia1 - it1) * g.d1 * g.d1.transpose();
  r.IO.noalias() += (ia2 - it2) * g.d2 * g.d2.transpose();
  r.IO += Steiner(prm.link1_mass, g.p1) + Steiner(prm.link2_mass, g.p2);
  return r;
}

Matrix6d AssembleMnu(double m, const BodyFrameInertia& bi) {
  Matrix6d M;
  M.block<3, 3>(0, 0) = m * Matrix3d::Identity();
  M.block<3, 3>(0, 3) = -Skew(bi.c);
  M.block<3, 3>(3, 0) = Skew(bi.c);
  M.block<3, 3>(3, 3) = bi.IO;
  return M;
}

// M_nu2 = d(body-frame generalized momentum)/d q2dot, column j:
// [sum m_i P_i e_j; sum m_i p_i x P_i e_j + Ib_i (A_i W_i e_j)], with
// A_1 W_1 = [-a, e_z, 0] and A_2 W_2 = [-a, e_z, -a] (B components).
Eigen::Matrix<double, 6, 3> ArmCoupling(const Geometry& g, const SatelliteParameters& prm,
                                        double ia1, double it1, double ia2, double it2) {
  const double h1 = 0.5 * prm.link1_length;
  const double l1 = prm.link1_length;
  const double h2 = 0.5 * prm.link2_length;
  const double m1 = prm.link1_mass, m2 = prm.link2_mass;
  const Vector3d ez = Vector3d::UnitZ();
  const Vector3d P1c[3] = {h1 * g.e1, (h1 * g.c1) * g.a, Vector3d::Zero()};
  const Vector3d P2c[3] = {l1 * g.e1 + h2 * g.e12, (l1 * g.c1 + h2 * g.c12) * g.a, h2 * g.e12};
  const Vector3d W1c[3] = {-g.a, ez, Vector3d::Zero()};
  const Vector3d W2c[3] = {-g.a, ez, -g.a};
  Eigen::Matrix<double, 6, 3> mnu2;
  for (int j = 0; j < 3; ++j) {
    mnu2.block<3, 1>(0, j) = m1 * P1c[j] + m2 * P2c[j];
    mnu2.block<3, 1>(3, j) = m1 * g.p1.cross(P1c[j]) + m2 * g.p2.cross(P2c[j]) +
                             LinkInertiaTimes(ia1, it1, g.d1, W1c[j]) +
                             LinkInertiaTimes(ia2, it2, g.d2, W2c[j]);
  }
  return mnu2;
}

}  // namespace

void SatelliteDynamics::BodyFrameMass(const Eigen::Vector3d& q2, Matrix6d* m_nu,
                                      Eigen::Matrix<double, 6, 3>* m_nu2) const {
  Vector9d q = Vector9d::Zero();
  q.segment<3>(6) = q2;
  const Geometry g = ComputeGeometry(parameters_, q);
  if (m_nu != nullptr) {
    *m_nu = AssembleMnu(total_mass_, ComputeBodyFrameInertia(g, parameters_, body_inertia_,
                                                             link1_axial_, link1_transverse_,
                                                             link2_axial_, link2_transverse_));
  }
  if (m_nu2 != nullptr) {
    *m_nu2 = ArmCoupling(g, parameters_, link1_axial_, link1_transverse_, link2_axial_,
                         link2_transverse_);
  }
}

void SatelliteDynamics::BodyMassBlocks(const Vector9d& q, Matrix6d* m11,
                                       Eigen::Matrix<double, 6, 3>* m12) const {
  const Geometry g = ComputeGeometry(parameters_, q);
  // g(q) = blockdiag(R^T, E); M11 = g^T M_nu g, M12 = g^T M_nu2.
  Matrix6d G = Matrix6d::Zero();
  G.block<3, 3>(0, 0) = g.R.transpose();
  G.block<3, 3>(3, 3) = EulerRate(g);
  if (m11 != nullptr) {
    const Matrix6d mnu =
        AssembleMnu(total_mass_, ComputeBodyFrameInertia(g, parameters_, body_inertia_,
                                                         link1_axial_, link1_transverse_,
                                                         link2_axial_, link2_transverse_));
    *m11 = G.transpose() * mnu * G;
  }
  if (m12 != nullptr) {
    *m12 = G.transpose() * ArmCoupling(g, parameters_, link1_axial_, link1_transverse_,
                                       link2_axial_, link2_transverse_);
  }
}

Vector9d SatelliteDynamics::Acceleration(const Vector9d& q, const Vector9d& qdot,
                                         const Vector9d& u) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  const double h1 = 0.5 * prm.link1_length;
  const double l1 = prm.link1_length;
  const double h2 = 0.5 * prm.link2_length;
  const double m1 = prm.link1_mass, m2 = prm.link2_mass;
  const Vector3d ez = Vector3d::UnitZ();

  // Rates.
  const Vector3d etadot = qdot.segment<3>(3);
  const Vector3d w(etadot.x() - g.st * etadot.z(),
                   g.cf * etadot.y() + g.sf * g.ct * etadot.z(),
                   -g.sf * etadot.y() + g.cf * g.ct * etadot.z());  // E etadot
  const Vector3d beta = EulerRateDotTimes(g, etadot);
  const double t1d = qdot(6), sd = qdot(7), t12d = qdot(6) + qdot(8);
  // Prescribed joint accelerations.
  const double t1dd = u(6), sdd = u(7), t12dd = u(6) + u(8);

  const Vector3d wrel1 = sd * ez - t1d * g.a;
  const Vector3d wrel2 = sd * ez - t12d * g.a;
  const Vector3d d1dot = t1d * g.e1 + (sd * g.c1) * g.a;
  const Vector3d d2dot = t12d * g.e12 + (sd * g.c12) * g.a;
  // Second derivatives of the link axes with the prescribed joint accelerations
  // (everything except the body's own acceleration).
  const Vector3d d1dd = t1dd * g.e1 + (sdd * g.c1 - 2.0 * g.s1 * t1d * sd) * g.a -
                        (t1d * t1d) * g.d1 - (g.c1 * sd * sd) * g.b;
  const Vector3d d2dd = t12dd * g.e12 + (sdd * g.c12 - 2.0 * g.s12 * t12d * sd) * g.a -
                        (t12d * t12d) * g.d2 - (g.c12 * sd * sd) * g.b;
  const Vector3d pdot1 = h1 * d1dot;
  const Vector3d pdot2 = l1 * d1dot + h2 * d2dot;
  // Known part of the link CoMs' accelerations, in B.
  const Vector3d kappa1 = w.cross(w.cross(g.p1)) + 2.0 * w.cross(pdot1) + h1 * d1dd;
  const Vector3d kappa2 = w.cross(w.cross(g.p2)) + 2.0 * w.cross(pdot2) + l1 * d1dd + h2 * d2dd;
  // Known part of the links' angular accelerations, in B.
  const Vector3d alpha1 = w.cross(wrel1) + (t1d * sd) * g.b + sdd * ez - t1dd * g.a;
  const Vector3d alpha2 = w.cross(wrel2) + (t12d * sd) * g.b + sdd * ez - t12dd * g.a;
  const Vector3d om1 = w + wrel1;
  const Vector3d om2 = w + wrel2;

  // Right-hand side: body wrench minus the known inertial forces, in B.
  const Vector3d m1k1 = m1 * kappa1, m2k2 = m2 * kappa2;
  Vector6d rhs;
  rhs.head<3>() = u.head<3>() - m1k1 - m2k2;
  const Vector3d Iw = body_inertia_.cwiseProduct(w);
  const double ga1 = (link1_axial_ - link1_transverse_) * g.d1.dot(om1);
  const double ga2 = (link2_axial_ - link2_transverse_) * g.d2.dot(om2);
  rhs.tail<3>() = u.segment<3>(3) - w.cross(Iw) - g.p1.cross(m1k1) - g.p2.cross(m2k2) -
                  LinkInertiaTimes(link1_axial_, link1_transverse_, g.d1, alpha1) -
                  LinkInertiaTimes(link2_axial_, link2_transverse_, g.d2, alpha2) -
                  ga1 * om1.cross(g.d1) - ga2 * om2.cross(g.d2);

  // M_nu (v_B_dot, omega_B_dot) = rhs.
  const BodyFrameInertia bi = ComputeBodyFrameInertia(g, prm, body_inertia_, link1_axial_,
                                                      link1_transverse_, link2_axial_,
                                                      link2_transverse_);
  // Block elimination of M_nu = L D L^T with L = [[I, 0], [[c]x / m, I]] and
  // D = blockdiag(m I, I_C), I_C = I_O + [c]x^2 / m the composite inertia about
  // the system's CoM (parallel-axis theorem): only a 3x3 Cholesky solve is left.
  const double m = total_mass_;
  const Matrix3d I_C = bi.IO - Steiner(1.0 / m, bi.c);
  const Vector3d f = rhs.head<3>();
  const Vector3d wdot = I_C.llt().solve(rhs.tail<3>() - bi.c.cross(f) / m);
  const Vector3d aB = (f + bi.c.cross(wdot)) / m;

  Vector9d qdd;
  qdd.head<3>() = g.R * aB;
  qdd.segment<3>(3) = EulerRateInverseTimes(g, wdot - beta);
  qdd.tail<3>() = u.tail<3>();
  return qdd;
}

Matrix9d SatelliteDynamics::InputMatrix(const Vector9d& q) const {
  const Geometry g = ComputeGeometry(parameters_, q);
  const BodyFrameInertia bi = ComputeBodyFrameInertia(g, parameters_, body_inertia_, link1_axial_,
                                                      link1_transverse_, link2_axial_,
                                                      link2_transverse_);
  const Eigen::Matrix<double, 6, 3> mnu2 = ArmCoupling(
      g, parameters_, link1_axial_, link1_transverse_, link2_axial_, link2_transverse_);
  // M11^-1 g^T = g^-1 M_nu^-1 and M11^-1 M12 = g^-1 M_nu^-1 M_nu2, with
  // g^-1 = blockdiag(R, E^-1). M_nu^-1 in closed form from the block elimination
  // M_nu = L D L^T (see Acceleration), C = [c]x, J = I_C^-1:
  //   M_nu^-1 = [[I/m + C^T J C / m^2, -C^T J / m], [-J C / m, J]],
  //   M_nu^-1 [F; T] = [(F + c x Y) / m; Y] with Y = J (T - c x F / m).
  const double m = total_mass_;
  const Matrix3d J = (bi.IO - Steiner(1.0 / m, bi.c)).inverse();
  const Matrix3d C = Skew(bi.c);
  const Matrix3d JC = J * C;
  const Matrix3d F = mnu2.topRows<3>();
  const Matrix3d Y = J * (mnu2.bottomRows<3>() - (C * F) / m);
  const Matrix3d Einv = EulerRateInverse(g);
  Matrix9d B;
  B.block<3, 3>(0, 0).noalias() = g.R * (Matrix3d::Identity() / m - (C * JC) / (m * m));  // C^T = -C
  B.block<3, 3>(0, 3).noalias() = g.R * ((C * J) / m);  // -C^T J / m = C J / m
  B.block<3, 3>(0, 6).noalias() = -g.R * ((F + C * Y) / m);
  B.block<3, 3>(3, 0).noalias() = -Einv * (JC / m);
  B.block<3, 3>(3, 3).noalias() = Einv * J;
  B.block<3, 3>(3, 6).noalias() = -Einv * Y;
  B.bottomRows<3>().setZero();
  B.bottomRightCorner<3, 3>().setIdentity();
  return B;
}

Matrix6d SatelliteDynamics::InputGain(const Vector9d& q) const {
  Matrix6d gt = Matrix6d::Zero();
  gt.block<3, 3>(0, 0) = EulerRotation(q(3), q(4), q(5));
  gt.block<3, 3>(3, 3) = EulerRateMatrix(q(3), q(4)).transpose();
  return gt;
}

// ---------------------------------------------------------------------------
// Momenta, energy, kinematics (from body velocities, independent of M).

namespace {

struct BodyVelocities {
  Vector3d v[3];  // CoM velocities in N
  Vector3d w[3];  // angular velocities in B components
};

BodyVelocities ComputeVelocities(const Geometry& g, const SatelliteParameters& prm,
                                 const Vector9d& qdot) {
  const Vector3d ez = Vector3d::UnitZ();
  const Vector3d w = EulerRate(g) * qdot.segment<3>(3);
  const double t1d = qdot(6), sd = qdot(7), t12d = qdot(6) + qdot(8);
  const Vector3d d1dot = t1d * g.e1 + (sd * g.c1) * g.a;
  const Vector3d d2dot = t12d * g.e12 + (sd * g.c12) * g.a;
  const Vector3d pdot1 = (0.5 * prm.link1_length) * d1dot;
  const Vector3d pdot2 = prm.link1_length * d1dot + (0.5 * prm.link2_length) * d2dot;
  BodyVelocities bv;
  bv.v[0] = qdot.head<3>();
  bv.v[1] = bv.v[0] + g.R * (w.cross(g.p1) + pdot1);
  bv.v[2] = bv.v[0] + g.R * (w.cross(g.p2) + pdot2);
  bv.w[0] = w;
  bv.w[1] = w + sd * ez - t1d * g.a;
  bv.w[2] = w + sd * ez - t12d * g.a;
  return bv;
}

}  // namespace

Eigen::Vector3d SatelliteDynamics::LinearMomentum(const Vector9d& q, const Vector9d& qdot) const {
  const Geometry g = ComputeGeometry(parameters_, q);
  const BodyVelocities bv = ComputeVelocities(g, parameters_, qdot);
  return parameters_.body_mass * bv.v[0] + parameters_.link1_mass * bv.v[1] +
         parameters_.link2_mass * bv.v[2];
}

Eigen::Vector3d SatelliteDynamics::AngularMomentum(const Vector9d& q, const Vector9d& qdot) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  const BodyVelocities bv = ComputeVelocities(g, prm, qdot);
  const Vector3d r0 = q.head<3>();
  const Vector3d r1 = r0 + g.R * g.p1;
  const Vector3d r2 = r0 + g.R * g.p2;
  // Spin angular momenta in B: I_i^B omega_i.
  const Vector3d spin = body_inertia_.cwiseProduct(bv.w[0]) +
                        LinkInertiaTimes(link1_axial_, link1_transverse_, g.d1, bv.w[1]) +
                        LinkInertiaTimes(link2_axial_, link2_transverse_, g.d2, bv.w[2]);
  return prm.body_mass * r0.cross(bv.v[0]) + prm.link1_mass * r1.cross(bv.v[1]) +
         prm.link2_mass * r2.cross(bv.v[2]) + g.R * spin;
}

double SatelliteDynamics::KineticEnergy(const Vector9d& q, const Vector9d& qdot) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  const BodyVelocities bv = ComputeVelocities(g, prm, qdot);
  const double translational = prm.body_mass * bv.v[0].squaredNorm() +
                               prm.link1_mass * bv.v[1].squaredNorm() +
                               prm.link2_mass * bv.v[2].squaredNorm();
  const double rotational =
      bv.w[0].dot(body_inertia_.cwiseProduct(bv.w[0])) +
      bv.w[1].dot(LinkInertiaTimes(link1_axial_, link1_transverse_, g.d1, bv.w[1])) +
      bv.w[2].dot(LinkInertiaTimes(link2_axial_, link2_transverse_, g.d2, bv.w[2]));
  return 0.5 * (translational + rotational);
}

Eigen::Vector3d SatelliteDynamics::CenterOfMass(const Vector9d& q) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  return q.head<3>() + g.R * ((prm.link1_mass * g.p1 + prm.link2_mass * g.p2) / total_mass_);
}

SatelliteKinematics SatelliteDynamics::ForwardKinematics(const Vector9d& q) const {
  const SatelliteParameters& prm = parameters_;
  const Geometry g = ComputeGeometry(prm, q);
  Matrix3d A1, A2;
  A1 << g.d1, g.a, g.e1;
  A2 << g.d2, g.a, g.e12;
  const Vector3d r0 = q.head<3>();
  SatelliteKinematics k;
  k.body_rotation = g.R;
  k.body_position = r0;
  k.link1_rotation = g.R * A1;
  k.link1_position = r0 + g.R * g.p1;
  k.link2_rotation = g.R * A2;
  k.link2_position = r0 + g.R * g.p2;
  k.shoulder = r0 + g.R * prm.shoulder;
  k.elbow = r0 + g.R * g.elbow;
  k.tip = r0 + g.R * (g.elbow + prm.link2_length * g.d2);
  k.link1_capsule = Capsule{k.shoulder, k.elbow, prm.link_radius};
  k.link2_capsule = Capsule{k.elbow, k.tip, prm.link_radius};
  return k;
}

Eigen::Vector3d SatelliteDynamics::TipPosition(const Vector9d& q) const {
  const Geometry g = ComputeGeometry(parameters_, q);
  return q.head<3>() + g.R * (g.elbow + parameters_.link2_length * g.d2);
}

}  // namespace safedock
