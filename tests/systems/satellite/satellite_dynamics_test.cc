// Tests of systems/satellite/satellite_dynamics.h. The truths used here are
// independent of the implementation under test: kinetic energy and momenta
// from finite differences of the forward kinematics, Lagrange's equations,
// the momentum and centre-of-mass theorems, the parallel-axis theorem, closed
// forms of the spec's kinematics, and long integrations with a hand-written RK4.

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "safedock/systems/satellite/rotations.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

// ---------------------------------------------------------------------------
// Heap-allocation counter: malloc is interposed (glibc only, not under
// sanitizers, which interpose malloc themselves). operator new and Eigen's
// dynamic allocations both end in malloc.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(address_sanitizer) && !__has_feature(thread_sanitizer) && !__has_feature(memory_sanitizer)
#define SAFEDOCK_TEST_COUNT_MALLOC 1
#endif
#else
#define SAFEDOCK_TEST_COUNT_MALLOC 1
#endif
#endif

#ifdef SAFEDOCK_TEST_COUNT_MALLOC
namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_malloc_calls{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace safedock {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

double MaxAbs(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.cwiseAbs().maxCoeff(); }

// Random configuration: position anywhere near the origin, |phi|, |theta| < 1.2,
// psi and the arm angles anywhere.
Vector9d RandomConfiguration(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), tilt(-1.2, 1.2), any(-kPi, kPi);
  Vector9d q;
  q << pos(rng), pos(rng), pos(rng), tilt(rng), tilt(rng), any(rng), any(rng), any(rng), any(rng);
  return q;
}

Vector9d RandomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> x(-scale, scale);
  Vector9d v;
  for (int i = 0; i < 9; ++i) v(i) = x(rng);
  return v;
}

// Inertias from the spec's closed forms (box and cylinder), not from the code.
Matrix3d BoxInertia(const SatelliteParameters& p) {
  const double m = p.body_mass, l = p.body_length, b = p.body_width, h = p.body_height;
  return Vector3d(m * (b * b + h * h) / 12, m * (l * l + h * h) / 12, m * (l * l + b * b) / 12).asDiagonal();
}
Matrix3d CylinderInertia(double m, double r, double l) {
  return Vector3d(m * r * r / 2, m * (3 * r * r + l * l) / 12, m * (3 * r * r + l * l) / 12).asDiagonal();
}

struct Bodies {
  double m[3];
  Matrix3d inertia[3];  // about the CoM, own frame
};

Bodies SpecBodies(const SatelliteParameters& p) {
  return Bodies{{p.body_mass, p.link1_mass, p.link2_mass},
                {BoxInertia(p), CylinderInertia(p.link1_mass, p.link_radius, p.link1_length),
                 CylinderInertia(p.link2_mass, p.link_radius, p.link2_length)}};
}

void Poses(const SatelliteKinematics& k, Vector3d r[3], Matrix3d R[3]) {
  r[0] = k.body_position;
  r[1] = k.link1_position;
  r[2] = k.link2_position;
  R[0] = k.body_rotation;
  R[1] = k.link1_rotation;
  R[2] = k.link2_rotation;
}

// Body velocities by central differences of the forward kinematics along
// q + t qdot: v_i = dr_i/dt (in N) and omega_i = axial(R_i^T dR_i/dt) (own frame).
struct FdVelocities {
  Vector3d r[3], v[3], omega[3];
  Matrix3d R[3];
};

FdVelocities VelocitiesByFiniteDifferences(const SatelliteDynamics& dyn, const Vector9d& q, const Vector9d& qdot,
                                           double h = 1e-5) {
  Vector3d rp[3], rm[3];
  Matrix3d Rp[3], Rm[3];
  FdVelocities out;
  Poses(dyn.ForwardKinematics(q + h * qdot), rp, Rp);
  Poses(dyn.ForwardKinematics(q - h * qdot), rm, Rm);
  Poses(dyn.ForwardKinematics(q), out.r, out.R);
  for (int i = 0; i < 3; ++i) {
    out.v[i] = (rp[i] - rm[i]) / (2 * h);
    out.omega[i] = Unskew(out.R[i].transpose() * (Rp[i] - Rm[i]) / (2 * h));
  }
  return out;
}

double IndependentKineticEnergy(const SatelliteDynamics& dyn, const Vector9d& q, const Vector9d& qdot) {
  const Bodies b = SpecBodies(dyn.parameters());
  const FdVelocities fd = VelocitiesByFiniteDifferences(dyn, q, qdot);
  double t = 0;
  for (int i = 0; i < 3; ++i) t += 0.5 * (b.m[i] * fd.v[i].squaredNorm() + fd.omega[i].dot(b.inertia[i] * fd.omega[i]));
  return t;
}

// Composite inertia of the locked system about its CoM, in N (parallel-axis theorem).
Matrix3d CompositeInertiaAboutCom(const SatelliteDynamics& dyn, const Vector9d& q, Vector3d* com) {
  const Bodies b = SpecBodies(dyn.parameters());
  Vector3d r[3];
  Matrix3d R[3];
  Poses(dyn.ForwardKinematics(q), r, R);
  const double m = b.m[0] + b.m[1] + b.m[2];
  const Vector3d c = (b.m[0] * r[0] + b.m[1] * r[1] + b.m[2] * r[2]) / m;
  Matrix3d inertia = Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vector3d d = r[i] - c;
    inertia += R[i] * b.inertia[i] * R[i].transpose() + b.m[i] * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  if (com != nullptr) *com = c;
  return inertia;
}

// ---------------------------------------------------------------------------
// A small fixed-step RK4 for s = (q, qdot) with a fixed input over each step.
struct State {
  Vector9d q, qdot;
};

State Rk4Step(const SatelliteDynamics& dyn, const State& s, const Vector9d& u, double dt) {
  auto f = [&](const State& x) { return State{x.qdot, dyn.Acceleration(x.q, x.qdot, u)}; };
  auto add = [](const State& x, const State& d, double a) { return State{x.q + a * d.q, x.qdot + a * d.qdot}; };
  const State k1 = f(s);
  const State k2 = f(add(s, k1, dt / 2));
  const State k3 = f(add(s, k2, dt / 2));
  const State k4 = f(add(s, k3, dt));
  return State{s.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q),
               s.qdot + dt / 6 * (k1.qdot + 2 * k2.qdot + 2 * k3.qdot + k4.qdot)};
}

// ---------------------------------------------------------------------------

TEST_CASE("SatelliteDynamics validates its parameters", "[satellite_dynamics]") {
  SatelliteParameters p;
  p.link2_mass = -1.0;
  CHECK_THROWS_AS(SatelliteDynamics(p), std::invalid_argument);
  CHECK_NOTHROW(SatelliteDynamics());
  CHECK(SatelliteDynamics().TotalMass() == 302.0);
}

TEST_CASE("Inertias are the spec's box and cylinder tensors", "[satellite_dynamics]") {
  const SatelliteDynamics dyn;
  // Spec: body diag(12.5, 31.25, 31.25); links diag(m r^2/2, m(3r^2+l^2)/12, same).
  CHECK(MaxAbs(dyn.BodyInertia() - Matrix3d(Vector3d(12.5, 31.25, 31.25).asDiagonal())) < 1e-13);
  const Matrix3d link = Vector3d(0.005, 1.03 / 12, 1.03 / 12).asDiagonal();
  CHECK(MaxAbs(dyn.Link1Inertia() - link) < 1e-15);
  CHECK(MaxAbs(dyn.Link2Inertia() - link) < 1e-15);
}

TEST_CASE("Forward kinematics: closed-form arm configurations", "[satellite_dynamics][kinematics]") {
  const SatelliteDynamics dyn;
  const SatelliteParameters& p = dyn.parameters();
  const double l1 = p.link1_length, l2 = p.link2_length;
  std::mt19937 rng(1);
  // (Plain blocks, not Catch2 sections: a section inside a loop runs only once.)
  for (int trial = 0; trial < 20; ++trial) {
    const Vector9d q_random = RandomConfiguration(rng);
    const Matrix3d R = EulerRotation(q_random(3), q_random(4), q_random(5));
    const Vector3d r0 = q_random.head<3>();
    const Vector3d S = r0 + R * p.shoulder;
    const Vector3d xB = R.col(0), yB = R.col(1), zB = R.col(2);

    {  // q2 = 0: arm stretched along +x of B
      Vector9d q = q_random;
      INFO("q2 = 0: arm stretched along +x of B; q = " << q.transpose());
      q.tail<3>().setZero();
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      CHECK(MaxAbs(k.shoulder - S) < 1e-14);
      CHECK(MaxAbs(k.elbow - (S + l1 * xB)) < 1e-14);
      CHECK(MaxAbs(k.tip - (S + (l1 + l2) * xB)) < 1e-14);
      CHECK(MaxAbs(dyn.TipPosition(q) - (S + (l1 + l2) * xB)) < 1e-14);
      CHECK(MaxAbs(k.link1_rotation - R) < 1e-14);
      CHECK(MaxAbs(k.link2_rotation - R) < 1e-14);
    }
    {  // theta1 = pi/2: arm straight up along +z of B, any psi1
      Vector9d q = q_random;
      INFO("theta1 = pi/2: arm straight up along +z of B, any psi1; q = " << q.transpose());
      q(6) = kPi / 2;
      q(8) = 0.0;
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      CHECK(MaxAbs(k.elbow - (S + l1 * zB)) < 1e-14);
      CHECK(MaxAbs(k.tip - (S + (l1 + l2) * zB)) < 1e-14);
    }
    {  // theta1 = pi/2, theta2 = -pi/2: link 1 up, link 2 horizontal at azimuth psi1
      Vector9d q = q_random;
      INFO("theta1 = pi/2, theta2 = -pi/2: link 1 up, link 2 horizontal at azimuth psi1; q = " << q.transpose());
      q(6) = kPi / 2;
      q(8) = -kPi / 2;
      const double s = q(7);
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      CHECK(MaxAbs(k.elbow - (S + l1 * zB)) < 1e-14);
      CHECK(MaxAbs(k.tip - (S + l1 * zB + l2 * (std::cos(s) * xB + std::sin(s) * yB))) < 1e-14);
    }
    {  // theta1 = 0, psi1 = pi/2, theta2 = pi: arm along +y, folded back onto the shoulder
      Vector9d q = q_random;
      INFO("theta1 = 0, psi1 = pi/2, theta2 = pi: arm along +y, folded back onto the shoulder; q = " << q.transpose());
      q(6) = 0.0;
      q(7) = kPi / 2;
      q(8) = kPi;
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      CHECK(MaxAbs(k.elbow - (S + l1 * yB)) < 1e-14);
      CHECK(MaxAbs(k.tip - (S + (l1 - l2) * yB)) < 1e-14);
    }
    {  // general q: the spec's d1, d2 formulas, midpoints, frames and capsules
      Vector9d q = q_random;
      INFO("general q: the spec's d1, d2 formulas, midpoints, frames and capsules; q = " << q.transpose());
      const double t1 = q(6), s1 = q(7), t12 = q(6) + q(8);
      const Vector3d d1(std::cos(t1) * std::cos(s1), std::cos(t1) * std::sin(s1), std::sin(t1));
      const Vector3d d2(std::cos(t12) * std::cos(s1), std::cos(t12) * std::sin(s1), std::sin(t12));
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      const Vector3d elbow = S + l1 * (R * d1);
      const Vector3d tip = elbow + l2 * (R * d2);
      CHECK(MaxAbs(k.body_rotation - R) < 1e-14);
      CHECK(MaxAbs(k.body_position - r0) == 0.0);
      CHECK(MaxAbs(k.elbow - elbow) < 1e-14);
      CHECK(MaxAbs(k.tip - tip) < 1e-14);
      CHECK(MaxAbs(dyn.TipPosition(q) - tip) < 1e-14);
      CHECK(MaxAbs(k.link1_position - (S + elbow) / 2) < 1e-14);
      CHECK(MaxAbs(k.link2_position - (elbow + tip) / 2) < 1e-14);
      // Link frames: R_B Rz(psi1) Ry(-theta1) and that times Ry(-theta2); x axes are the link axes.
      CHECK(MaxAbs(k.link1_rotation - R * Rz(s1) * Ry(-t1)) < 1e-14);
      CHECK(MaxAbs(k.link2_rotation - R * Rz(s1) * Ry(-t1) * Ry(-q(8))) < 1e-14);
      CHECK(MaxAbs(k.link1_rotation.col(0) - R * d1) < 1e-14);
      CHECK(MaxAbs(k.link2_rotation.col(0) - R * d2) < 1e-14);
      for (const Matrix3d& Ri : {k.link1_rotation, k.link2_rotation}) {
        CHECK(MaxAbs(Ri.transpose() * Ri - Matrix3d::Identity()) < 1e-14);
        CHECK(Ri.determinant() == Approx(1.0).margin(1e-14));
      }
      CHECK(MaxAbs(k.link1_capsule.a - S) < 1e-14);
      CHECK(MaxAbs(k.link1_capsule.b - elbow) < 1e-14);
      CHECK(MaxAbs(k.link2_capsule.a - elbow) < 1e-14);
      CHECK(MaxAbs(k.link2_capsule.b - tip) < 1e-14);
      CHECK(k.link1_capsule.radius == p.link_radius);
      CHECK(k.link2_capsule.radius == p.link_radius);
      // Centre of mass: mass-weighted mean of the three CoMs.
      const Vector3d com = (p.body_mass * r0 + p.link1_mass * k.link1_position + p.link2_mass * k.link2_position) /
                           dyn.TotalMass();
      CHECK(MaxAbs(dyn.CenterOfMass(q) - com) < 1e-14);
    }
  }
}

TEST_CASE("Positive theta1 lifts the arm away from the top face", "[satellite_dynamics][kinematics]") {
  const SatelliteDynamics dyn;
  Vector9d q = Vector9d::Zero();
  q(6) = 0.3;
  // Body at the identity: "up" is +z of N.
  CHECK(dyn.ForwardKinematics(q).elbow.z() > dyn.parameters().shoulder.z());
}

TEST_CASE("Mass matrix is symmetric positive definite", "[satellite_dynamics][mass_matrix]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Matrix9d M = dyn.MassMatrix(q);
    INFO("q = " << q.transpose());
    CHECK(MaxAbs(M - M.transpose()) <= 1e-13 * MaxAbs(M));
    const Eigen::LLT<Matrix9d> llt(M);
    CHECK(llt.info() == Eigen::Success);
    // Translational block is the total mass.
    CHECK(MaxAbs(M.topLeftCorner<3, 3>() - dyn.TotalMass() * Matrix3d::Identity()) < 1e-12);
  }
}

TEST_CASE("Mass matrix is the Hessian of an independently computed kinetic energy",
          "[satellite_dynamics][mass_matrix]") {
  // T(q, qdot) from finite differences of the forward kinematics (body
  // velocities and R^T Rdot), with the spec's inertia formulas. T is a quadratic
  // form in qdot, so its Hessian follows exactly by polarization:
  // M_ii = 2 T(e_i), M_ij = T(e_i + e_j) - T(e_i) - T(e_j).
  // Error budget (h = 1e-5, |r| < 4 m): truncation ~h^2 ~ 1e-10 in the
  // velocities, round-off ~eps |r| / h ~ 1e-10; times m ~ 300 kg: ~1e-7.
  const SatelliteDynamics dyn;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    Matrix9d H;
    double t_unit[9];
    for (int i = 0; i < 9; ++i) t_unit[i] = IndependentKineticEnergy(dyn, q, Vector9d::Unit(i));
    for (int i = 0; i < 9; ++i) {
      H(i, i) = 2 * t_unit[i];
      for (int j = i + 1; j < 9; ++j) {
        H(i, j) = H(j, i) = IndependentKineticEnergy(dyn, q, Vector9d::Unit(i) + Vector9d::Unit(j)) - t_unit[i] - t_unit[j];
      }
    }
    const Matrix9d M = dyn.MassMatrix(q);
    INFO("q = " << q.transpose() << "\nM - H =\n" << (M - H));
    CHECK(MaxAbs(M - H) < 1e-6);
    // The small arm entries are checked, too (not swamped by the 302 kg entries).
    CHECK(MaxAbs((M - H).bottomRightCorner<3, 3>()) < 1e-7);
  }
}

TEST_CASE("Kinetic energy and momenta agree with finite differences of the kinematics",
          "[satellite_dynamics][momentum]") {
  const SatelliteDynamics dyn;
  const Bodies b = SpecBodies(dyn.parameters());
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Vector9d qdot = RandomVector(rng, 1.0);
    const FdVelocities fd = VelocitiesByFiniteDifferences(dyn, q, qdot);
    Vector3d p = Vector3d::Zero(), l = Vector3d::Zero();
    double t = 0;
    for (int i = 0; i < 3; ++i) {
      p += b.m[i] * fd.v[i];
      l += fd.r[i].cross(b.m[i] * fd.v[i]) + fd.R[i] * b.inertia[i] * fd.omega[i];
      t += 0.5 * (b.m[i] * fd.v[i].squaredNorm() + fd.omega[i].dot(b.inertia[i] * fd.omega[i]));
    }
    CHECK(MaxAbs(dyn.LinearMomentum(q, qdot) - p) < 1e-7);
    CHECK(MaxAbs(dyn.AngularMomentum(q, qdot) - l) < 1e-7);
    CHECK(dyn.KineticEnergy(q, qdot) == Approx(t).epsilon(1e-9));
    // And T = qdot^T M qdot / 2.
    CHECK(dyn.KineticEnergy(q, qdot) == Approx(0.5 * qdot.dot(dyn.MassMatrix(q) * qdot)).epsilon(1e-12));
  }
}

TEST_CASE("Bias satisfies Lagrange's equations", "[satellite_dynamics][bias]") {
  // For T = qdot^T M(q) qdot / 2: k = Mdot qdot - (1/2) d/dq (qdot^T M qdot),
  // with Mdot = dM/dq . qdot; both by central differences of MassMatrix (itself
  // checked against the independent kinetic energy above). h = 1e-5: truncation
  // ~h^2 |d^3 M| |qdot|^2 ~ 1e-8, round-off ~eps |M| |qdot|^2 / h ~ 1e-8.
  const SatelliteDynamics dyn;
  std::mt19937 rng(5);
  const double h = 1e-5;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Vector9d qdot = RandomVector(rng, 1.0);
    Vector9d k = (dyn.MassMatrix(q + h * qdot) - dyn.MassMatrix(q - h * qdot)) / (2 * h) * qdot;
    for (int j = 0; j < 9; ++j) {
      const Vector9d e = h * Vector9d::Unit(j);
      k(j) -= 0.5 * (qdot.dot(dyn.MassMatrix(q + e) * qdot) - qdot.dot(dyn.MassMatrix(q - e) * qdot)) / (2 * h);
    }
    INFO("q = " << q.transpose() << "\nqdot = " << qdot.transpose());
    CHECK(MaxAbs(dyn.Bias(q, qdot) - k) < 1e-6);
    // Quadratic in qdot.
    CHECK(MaxAbs(dyn.Bias(q, 2.0 * qdot) - 4.0 * dyn.Bias(q, qdot)) < 1e-12 * (1 + MaxAbs(dyn.Bias(q, qdot))));
  }
}

TEST_CASE("InputGain maps the body wrench to generalized forces by virtual power",
          "[satellite_dynamics][input]") {
  // Power of force f (in B) at the body CoM and torque tau (in B):
  // f . (R_B^T xdot) + tau . omega_B must equal (g^T u)^T q1dot for all q1dot.
  const SatelliteDynamics dyn;
  std::mt19937 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Vector9d qdot = RandomVector(rng, 1.0);
    const Vector9d u = RandomVector(rng, 5.0);
    const Matrix3d R = EulerRotation(q(3), q(4), q(5));
    // omega_B from R^T Rdot by finite differences (independent of E).
    const double h = 1e-6;
    const Matrix3d Rp = dyn.ForwardKinematics(q + h * qdot).body_rotation;
    const Matrix3d Rm = dyn.ForwardKinematics(q - h * qdot).body_rotation;
    const Vector3d omega_B = Unskew(R.transpose() * (Rp - Rm) / (2 * h));
    const double power = u.head<3>().dot(R.transpose() * qdot.head<3>()) + u.segment<3>(3).dot(omega_B);
    const Matrix6d gt = dyn.InputGain(q);
    CHECK((gt * u.head<6>()).dot(qdot.head<6>()) == Approx(power).margin(1e-8));
    CHECK(MaxAbs(gt.topLeftCorner<3, 3>() - R) < 1e-15);
    CHECK(MaxAbs(gt.bottomRightCorner<3, 3>() - EulerRateMatrix(q(3), q(4)).transpose()) < 1e-15);
    CHECK(MaxAbs(gt.topRightCorner<3, 3>()) == 0.0);
    CHECK(MaxAbs(gt.bottomLeftCorner<3, 3>()) == 0.0);
  }
}

TEST_CASE("Acceleration solves the first six rows of M qddot + k = Q with prescribed joint accelerations",
          "[satellite_dynamics][acceleration]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Vector9d qdot = RandomVector(rng, 1.0);
    const Vector9d u = RandomVector(rng, 10.0);
    const Matrix9d M = dyn.MassMatrix(q);
    const Vector9d k = dyn.Bias(q, qdot);
    const Matrix6d gt = dyn.InputGain(q);
    Vector9d expected;
    expected.head<6>() = M.topLeftCorner<6, 6>().ldlt().solve(-k.head<6>() + gt * u.head<6>() -
                                                            M.topRightCorner<6, 3>() * u.tail<3>());
    expected.tail<3>() = u.tail<3>();
    const Vector9d a = dyn.Acceleration(q, qdot, u);
    INFO("q = " << q.transpose());
    CHECK(MaxAbs(a - expected) < 1e-11 * (1 + MaxAbs(expected)));
    CHECK(a.tail<3>() == u.tail<3>());
  }
}

TEST_CASE("The -M12 u7..9 reaction term matters", "[satellite_dynamics][acceleration]") {
  // From rest, accelerating the joints alone must move (and turn) the body.
  const SatelliteDynamics dyn;
  std::mt19937 rng(8);
  const Vector9d q = RandomConfiguration(rng);
  Vector9d u = Vector9d::Zero();
  u.tail<3>() << 1.0, -0.5, 0.7;
  const Vector9d a = dyn.Acceleration(q, Vector9d::Zero(), u);
  CHECK(a.head<3>().norm() > 1e-4);
  CHECK(a.segment<3>(3).norm() > 1e-4);
  // ... in such a way that the system's CoM stays put (checked by finite differences).
  const double h = 1e-5;
  CHECK(MaxAbs((dyn.CenterOfMass(q + h * a) - dyn.CenterOfMass(q - h * a)) / (2 * h)) < 1e-9);
}

TEST_CASE("InputMatrix has the structure [[M11^-1 g^T, -M11^-1 M12], [0, I3]] and Acceleration is affine in u",
          "[satellite_dynamics][input]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Matrix9d M = dyn.MassMatrix(q);
    const Matrix6d gt = dyn.InputGain(q);
    const auto ldlt = M.topLeftCorner<6, 6>().ldlt();
    const Matrix9d B = dyn.InputMatrix(q);
    const Matrix6d top_left = ldlt.solve(gt);
    const Eigen::Matrix<double, 6, 3> top_right = -ldlt.solve(M.topRightCorner<6, 3>());
    const double scale = MaxAbs(B);
    CHECK(MaxAbs(B.topLeftCorner<6, 6>() - top_left) < 1e-12 * scale);
    CHECK(MaxAbs(B.topRightCorner<6, 3>() - top_right) < 1e-12 * scale);
    CHECK(MaxAbs(B.bottomLeftCorner<3, 6>()) == 0.0);
    CHECK(MaxAbs(B.bottomRightCorner<3, 3>() - Matrix3d::Identity()) == 0.0);

    const Vector9d qdot = RandomVector(rng, 1.0);
    const Vector9d u = RandomVector(rng, 10.0);
    const Vector9d f = dyn.Acceleration(q, qdot, Vector9d::Zero());
    CHECK(MaxAbs(dyn.Acceleration(q, qdot, u) - (f + B * u)) < 1e-12 * (1 + MaxAbs(f) + MaxAbs(B * u)));

    Matrix6d m11;
    Eigen::Matrix<double, 6, 3> m12;
    dyn.BodyMassBlocks(q, &m11, &m12);
    CHECK(MaxAbs(m11 - M.topLeftCorner<6, 6>()) < 1e-12 * MaxAbs(M));
    CHECK(MaxAbs(m12 - M.topRightCorner<6, 3>()) < 1e-12 * MaxAbs(M));
  }
}

TEST_CASE("BodyFrameMass factorizes M11 and M12 through g = InputGain^T", "[satellite_dynamics][mass_matrix]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(10);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    Matrix6d mnu;
    Eigen::Matrix<double, 6, 3> mnu2;
    dyn.BodyFrameMass(q.tail<3>(), &mnu, &mnu2);
    const Matrix6d g = dyn.InputGain(q).transpose();
    const Matrix9d M = dyn.MassMatrix(q);
    CHECK(MaxAbs(g.transpose() * mnu * g - M.topLeftCorner<6, 6>()) < 1e-12 * MaxAbs(M));
    CHECK(MaxAbs(g.transpose() * mnu2 - M.topRightCorner<6, 3>()) < 1e-12 * MaxAbs(M));
    // Its translational block is m I and its rotational block is the composite
    // inertia about the body's CoM in B (parallel-axis theorem, independent).
    CHECK(MaxAbs(mnu.topLeftCorner<3, 3>() - dyn.TotalMass() * Matrix3d::Identity()) < 1e-12);
    Vector9d q_ident = Vector9d::Zero();
    q_ident.tail<3>() = q.tail<3>();
    Vector3d com;
    const Matrix3d ic = CompositeInertiaAboutCom(dyn, q_ident, &com);  // B = N at zero body pose
    const Matrix3d io = ic + dyn.TotalMass() * (com.squaredNorm() * Matrix3d::Identity() - com * com.transpose());
    CHECK(MaxAbs(mnu.bottomRightCorner<3, 3>() - io) < 1e-11);
  }
}

// Central differences in time of a quantity along the motion, using
// q(t +- h) ~ q +- h qdot + h^2/2 qddot and qdot(t +- h) ~ qdot +- h qddot.
// Both the Taylor truncation of the states (O(h^3) in q, O(h^2) in qdot) and
// the central difference itself leave an O(h^2) error in the derivative.
template <typename F>
Vector3d TimeDerivative(F quantity, const Vector9d& q, const Vector9d& qdot, const Vector9d& qddot, double h) {
  const Vector9d qp = q + h * qdot + 0.5 * h * h * qddot, qm = q - h * qdot + 0.5 * h * h * qddot;
  return (quantity(qp, qdot + h * qddot) - quantity(qm, qdot - h * qddot)) / (2 * h);
}

TEST_CASE("Momentum balance along the motion (differential form)", "[satellite_dynamics][momentum]") {
  // h = 1e-4: O(h^2) ~ 1e-8 times third time derivatives of order 1..10 in
  // units of the momenta (|P| ~ 300 kg m/s), round-off ~eps |P| / h ~ 1e-10;
  // tolerance 1e-6 * (1 + |P|) per second. The body's own momentum changes
  // at least 1e3 times faster, so the cancellation is real.
  const SatelliteDynamics dyn;
  const SatelliteParameters& p = dyn.parameters();
  std::mt19937 rng(11);
  const double h = 1e-4;
  auto P = [&](const Vector9d& q, const Vector9d& qd) { return dyn.LinearMomentum(q, qd); };
  auto L = [&](const Vector9d& q, const Vector9d& qd) { return dyn.AngularMomentum(q, qd); };
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Vector9d qdot = RandomVector(rng, 1.0);
    const Vector9d u_random = RandomVector(rng, 10.0);

    {  // no body wrench: both momenta are conserved
      Vector9d u = u_random;
      u.head<6>().setZero();
      const Vector9d qdd = dyn.Acceleration(q, qdot, u);
      const Vector3d dP = TimeDerivative(P, q, qdot, qdd, h);
      const Vector3d dL = TimeDerivative(L, q, qdot, qdd, h);
      const double tolP = 1e-6 * (1 + P(q, qdot).norm());
      const double tolL = 1e-6 * (1 + L(q, qdot).norm());
      INFO("q = " << q.transpose() << "\ndP/dt = " << dP.transpose() << "\ndL/dt = " << dL.transpose());
      CHECK(dP.norm() < tolP);
      CHECK(dL.norm() < tolL);
      // Not vacuous: the body's own linear momentum changes.
      CHECK(p.body_mass * qdd.head<3>().norm() > 1e3 * tolP);
    }
    {  // with a body wrench: dP/dt = R_B f, dL_O/dt = r0 x R_B f + R_B tau
      const Vector9d& u = u_random;
      const Vector9d qdd = dyn.Acceleration(q, qdot, u);
      const Matrix3d R = EulerRotation(q(3), q(4), q(5));
      const Vector3d force = R * u.head<3>();
      const Vector3d torque = q.head<3>().cross(force) + R * u.segment<3>(3);
      const Vector3d dP = TimeDerivative(P, q, qdot, qdd, h);
      const Vector3d dL = TimeDerivative(L, q, qdot, qdd, h);
      CHECK((dP - force).norm() < 1e-6 * (1 + P(q, qdot).norm()));
      CHECK((dL - torque).norm() < 1e-6 * (1 + L(q, qdot).norm()));
    }
  }
}

TEST_CASE("Centre of mass accelerates as R_B f / m whatever the arm does", "[satellite_dynamics][momentum]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    const Matrix3d R = EulerRotation(q(3), q(4), q(5));
    Vector9d u_force = Vector9d::Zero();
    u_force.head<3>() = RandomVector(rng, 10.0).head<3>();
    const Vector3d expected = R * u_force.head<3>() / dyn.TotalMass();

    {  // from rest with the arm locked: J_com qddot
      const Vector9d qdd = dyn.Acceleration(q, Vector9d::Zero(), u_force);
      const double h = 1e-5;
      // At rest the CoM acceleration is J_com qddot = d/de com(q + e qddot).
      const Vector3d a = (dyn.CenterOfMass(q + h * qdd) - dyn.CenterOfMass(q - h * qdd)) / (2 * h);
      CHECK(MaxAbs(a - expected) < 1e-9);
      CHECK(qdd.tail<3>().isZero(0.0));
    }
    {  // moving, with arbitrary joint accelerations: second difference in time
      const Vector9d qdot = RandomVector(rng, 1.0);
      Vector9d u = u_force;
      u.tail<3>() = RandomVector(rng, 2.0).tail<3>();
      u.segment<3>(3) = RandomVector(rng, 2.0).head<3>();  // a pure torque does not move the CoM
      const Vector9d qdd = dyn.Acceleration(q, qdot, u);
      // com along q(t) = q + t qdot + t^2/2 qddot; its second derivative at t = 0
      // is the CoM acceleration. h = 1e-3: truncation h^2/12 |com''''| ~ 1e-7,
      // round-off ~eps |com| / h^2 ~ 1e-9.
      const double h = 1e-3;
      auto com = [&](double t) { return dyn.CenterOfMass(q + t * qdot + 0.5 * t * t * qdd); };
      const Vector3d a = (com(h) - 2 * com(0) + com(-h)) / (h * h);
      CHECK(MaxAbs(a - expected) < 1e-5);
    }
  }
}

TEST_CASE("Pure torque about a principal axis of the locked system", "[satellite_dynamics][momentum]") {
  // From rest with the arm locked (u7..9 = 0), a torque tau n about a principal
  // axis n of the composite inertia about the system CoM gives the rigid
  // system the angular acceleration tau / I_n about n, and the CoM stays put.
  const SatelliteDynamics dyn;
  std::mt19937 rng(13);
  const double tau = 3.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector9d q = RandomConfiguration(rng);
    Vector3d com;
    const Matrix3d inertia = CompositeInertiaAboutCom(dyn, q, &com);
    const Eigen::SelfAdjointEigenSolver<Matrix3d> principal(inertia);
    REQUIRE(principal.info() == Eigen::Success);
    const Matrix3d R = dyn.ForwardKinematics(q).body_rotation;
    for (int axis = 0; axis < 3; ++axis) {
      const Vector3d n = principal.eigenvectors().col(axis);
      const double moment = principal.eigenvalues()(axis);
      Vector9d u = Vector9d::Zero();
      u.segment<3>(3) = R.transpose() * (tau * n);  // torque in B
      const Vector9d qdd = dyn.Acceleration(q, Vector9d::Zero(), u);
      // Angular acceleration in N from the body rotation: at rest it is the axial
      // vector of (dR/de along qddot) R^T (no Euler-rate matrix involved).
      const double h = 1e-5;
      const Matrix3d dR = (dyn.ForwardKinematics(q + h * qdd).body_rotation -
                           dyn.ForwardKinematics(q - h * qdd).body_rotation) / (2 * h);
      const Vector3d alpha = Unskew(dR * R.transpose());
      INFO("q = " << q.transpose() << "\naxis " << axis << " moment " << moment);
      CHECK(MaxAbs(alpha - (tau / moment) * n) < 1e-8);
      // Locked arm: the links turn with the body.
      const Matrix3d dR1 = (dyn.ForwardKinematics(q + h * qdd).link1_rotation -
                            dyn.ForwardKinematics(q - h * qdd).link1_rotation) / (2 * h);
      CHECK(MaxAbs(Unskew(dR1 * dyn.ForwardKinematics(q).link1_rotation.transpose()) - alpha) < 1e-8);
      // The CoM does not accelerate.
      CHECK(MaxAbs((dyn.CenterOfMass(q + h * qdd) - dyn.CenterOfMass(q - h * qdd)) / (2 * h)) < 1e-9);
    }
  }
}

TEST_CASE("RK4 over 20 s with random arm accelerations conserves momenta and the CoM drifts uniformly",
          "[satellite_dynamics][momentum][integration]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> accel(-0.3, 0.3);
  for (int run = 0; run < 3; ++run) {
    State s;
    s.q = RandomConfiguration(rng);
    s.q(3) *= 0.3;  // |phi|, |theta| < 0.36: the tumbling below stays far from theta = pi/2
    s.q(4) *= 0.3;
    s.qdot = RandomVector(rng, 0.1);
    s.qdot.segment<3>(3) *= 0.3;  // body rates < 0.03 rad/s
    s.qdot.tail<3>() = RandomVector(rng, 0.5).tail<3>();
    const Vector3d p0 = dyn.LinearMomentum(s.q, s.qdot);
    const Vector3d l0 = dyn.AngularMomentum(s.q, s.qdot);
    const Vector3d c0 = dyn.CenterOfMass(s.q);
    const Vector3d vc = p0 / dyn.TotalMass();
    const double dt = 1e-3;
    const int steps_per_segment = 1000;  // a new random u7..9 every second
    Vector9d u = Vector9d::Zero();
    double max_dp = 0, max_dl = 0, max_dc = 0;
    for (int step = 0; step < 20000; ++step) {
      if (step % steps_per_segment == 0) u.tail<3>() << accel(rng), accel(rng), accel(rng);
      s = Rk4Step(dyn, s, u, dt);
      const double t = (step + 1) * dt;
      max_dp = std::max(max_dp, (dyn.LinearMomentum(s.q, s.qdot) - p0).norm());
      max_dl = std::max(max_dl, (dyn.AngularMomentum(s.q, s.qdot) - l0).norm());
      max_dc = std::max(max_dc, (dyn.CenterOfMass(s.q) - (c0 + t * vc)).norm());
    }
    INFO("run " << run << ": |P0| = " << p0.norm() << ", |L0| = " << l0.norm() << ", |vc| = " << vc.norm());
    CHECK(std::isfinite(s.q.norm()));
    CHECK(std::abs(s.q(4)) < 1.2);
    CHECK(max_dp <= 1e-8 * p0.norm());
    CHECK(max_dl <= 1e-8 * l0.norm());
    CHECK(max_dc <= 1e-8 * (c0.norm() + 20.0 * vc.norm()));
    // The arm really moved (the body felt the reaction).
    CHECK(s.qdot.tail<3>().norm() > 0.05);
  }
}

TEST_CASE("RK4 over 20 s with u = 0 and a locked arm conserves kinetic energy",
          "[satellite_dynamics][energy][integration]") {
  const SatelliteDynamics dyn;
  std::mt19937 rng(15);
  for (int run = 0; run < 3; ++run) {
    State s;
    s.q = RandomConfiguration(rng);
    s.q(3) *= 0.3;
    s.q(4) *= 0.3;
    s.qdot = RandomVector(rng, 0.1);
    s.qdot.segment<3>(3) *= 0.3;
    s.qdot.tail<3>().setZero();
    const Vector9d q0 = s.q;
    const double t0 = dyn.KineticEnergy(s.q, s.qdot);
    const Vector3d l0 = dyn.AngularMomentum(s.q, s.qdot);
    double max_dt = 0;
    for (int step = 0; step < 20000; ++step) {
      s = Rk4Step(dyn, s, Vector9d::Zero(), 1e-3);
      max_dt = std::max(max_dt, std::abs(dyn.KineticEnergy(s.q, s.qdot) - t0));
    }
    INFO("run " << run << ": T0 = " << t0);
    CHECK(max_dt <= 1e-9 * t0);
    CHECK(s.qdot.tail<3>().isZero(0.0));
    CHECK((dyn.AngularMomentum(s.q, s.qdot) - l0).norm() <= 1e-8 * l0.norm());
    // The body did turn (the test is not about a body at rest).
    CHECK((s.q.segment<3>(3) - q0.segment<3>(3)).norm() > 0.01);
  }
}

TEST_CASE("Hot-path methods do not allocate on the heap", "[satellite_dynamics][allocation]") {
#ifdef SAFEDOCK_TEST_COUNT_MALLOC
  const SatelliteDynamics dyn;
  std::mt19937 rng(16);
  const Vector9d q = RandomConfiguration(rng), qdot = RandomVector(rng, 1.0), u = RandomVector(rng, 5.0);
  double sink = 0;
  g_malloc_calls = 0;
  g_count_mallocs = true;
  for (int i = 0; i < 10; ++i) {
    sink += dyn.Acceleration(q, qdot, u).sum();
    sink += dyn.MassMatrix(q).sum();
    sink += dyn.Bias(q, qdot).sum();
    sink += dyn.InputMatrix(q).sum();
    sink += dyn.InputGain(q).sum();
    Matrix6d m11;
    Eigen::Matrix<double, 6, 3> m12;
    dyn.BodyMassBlocks(q, &m11, &m12);
    dyn.BodyFrameMass(q.tail<3>(), &m11, &m12);
    sink += m11.sum() + m12.sum();
    sink += dyn.LinearMomentum(q, qdot).sum() + dyn.AngularMomentum(q, qdot).sum();
    sink += dyn.KineticEnergy(q, qdot) + dyn.CenterOfMass(q).sum() + dyn.TipPosition(q).sum();
    sink += dyn.ForwardKinematics(q).tip.sum();
  }
  g_count_mallocs = false;
  const long calls = g_malloc_calls.load();
  // The counter works: a deliberate allocation is seen.
  g_count_mallocs = true;
  void* volatile probe = std::malloc(16);
  g_count_mallocs = false;
  std::free(probe);
  CHECK(std::isfinite(sink));
  CHECK(calls == 0);
  CHECK(g_malloc_calls.load() == calls + 1);
#else
  WARN("malloc interposition unavailable in this build (sanitizer or non-glibc): not checked");
#endif
}

TEST_CASE("The model can be shared between threads", "[satellite_dynamics]") {
  // No mutable state: two threads using one object reproduce the sequential results bit for bit.
  const SatelliteDynamics dyn;
  std::mt19937 rng(17);
  std::vector<Vector9d> q(500), qdot(500), u(500), expected(500);
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i] = RandomConfiguration(rng);
    qdot[i] = RandomVector(rng, 1.0);
    u[i] = RandomVector(rng, 5.0);
    expected[i] = dyn.Acceleration(q[i], qdot[i], u[i]);
  }
  std::vector<Vector9d> out_a(q.size()), out_b(q.size());
  auto work = [&](std::vector<Vector9d>* out) {
    for (int rep = 0; rep < 20; ++rep)
      for (std::size_t i = 0; i < q.size(); ++i) (*out)[i] = dyn.Acceleration(q[i], qdot[i], u[i]);
  };
  std::thread ta(work, &out_a), tb(work, &out_b);
  ta.join();
  tb.join();
  CHECK(out_a == expected);
  CHECK(out_b == expected);
}

}  // namespace
}  // namespace safedock
