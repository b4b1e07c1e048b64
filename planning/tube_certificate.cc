#include "safedock/planning/tube_certificate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "safedock/common/format.h"

namespace safedock {

namespace {

constexpr double kDistanceAccuracy = 2e-6;  // [m], FCL's (libccd GJK) distance accuracy

using Jacobian = Eigen::Matrix<double, 3, 9>;

// d x / d q at q for the point x of the chaser: each angle's column is its unit axis
// (in N) times the point's lever about the axis; the translations' are the identity.
// `on_link2`: the point is on link 2 (theta2 moves it). docs/planning.md, local bound.
Jacobian PointJacobian(const Vector9d& q, const SatelliteKinematics& k, const Eigen::Vector3d& x, bool arm,
                       bool on_link2) {
  Jacobian j = Jacobian::Zero();
  j.leftCols<3>().setIdentity();
  const double psi = q[5], theta = q[4], psi1 = q[7];
  const Eigen::Vector3d lever = x - k.body_position;
  const Eigen::Vector3d a_psi = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a_theta(-std::sin(psi), std::cos(psi), 0.0);
  const Eigen::Vector3d a_phi(std::cos(psi) * std::cos(theta), std::sin(psi) * std::cos(theta), -std::sin(theta));
  j.col(3) = a_phi.cross(lever);
  j.col(4) = a_theta.cross(lever);
  j.col(5) = a_psi.cross(lever);
  if (!arm) return j;
  const Eigen::Vector3d a_psi1 = k.body_rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a_theta1 = k.body_rotation * Eigen::Vector3d(std::sin(psi1), -std::cos(psi1), 0.0);
  j.col(6) = a_theta1.cross(x - k.shoulder);
  j.col(7) = a_psi1.cross(x - k.shoulder);
  if (on_link2) j.col(8) = a_theta1.cross(x - k.elbow);
  return j;
}

double SpectralNorm(const Eigen::Matrix3d& jjt) {
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(jjt, Eigen::EigenvaluesOnly)
                                     .eigenvalues()
                                     .maxCoeff()));
}

// The smallest rho >= 0 with (a + K rho) rho = c, K > 0 (the local bound's inverse).
double QuadraticRoot(double a, double k, double c) {
  if (!(c > 0.0)) return 0.0;
  return 2.0 * c / (a + std::sqrt(a * a + 4.0 * k * c));  // the stable form of (-a + sqrt(a^2 + 4 K c)) / (2 K)
}

}  // namespace

std::string CertificateResult::Summary() const {
  if (certified) {
    return "certified on [" + FormatForMessage(t_begin) + ", " + FormatForMessage(t_end) + "] s: smallest slack " + FormatForMessage(min_slack) +
           " m at t = " + FormatForMessage(min_slack_time) + " s";
  }
  return "NOT certified: first failure at t = " + FormatForMessage(failure_time) + " s, " + failure_pair + ": clearance " +
         FormatForMessage(failure_distance) + " m <= needed " + FormatForMessage(failure_needed) + " m";
}

TubeCertificate::TubeCertificate(const SatelliteParameters& p) : dynamics_(p) {
  const double s = p.shoulder.norm();
  const double l1 = p.link1_length, l2 = p.link2_length;
  const double wb = 0.5 * std::sqrt(p.body_length * p.body_length + p.body_width * p.body_width +
                                    p.body_height * p.body_height);
  // |dp| <= |dr| + W (|dphi| + |dtheta| + |dpsi|) + (joint terms), then Cauchy-Schwarz
  // over the 9 error components (docs/planning.md).
  lipschitz_.body = std::sqrt(1.0 + 3.0 * wb * wb);
  lipschitz_.link1 = std::sqrt(1.0 + 3.0 * (s + l1) * (s + l1) + 2.0 * l1 * l1);
  lipschitz_.link2 = std::sqrt(1.0 + 3.0 * (s + l1 + l2) * (s + l1 + l2) + 2.0 * (l1 + l2) * (l1 + l2) + l2 * l2);
  lipschitz_.link2_in_body = std::sqrt(2.0 * (l1 + l2) * (l1 + l2) + l2 * l2);
  // Jacobian Lipschitz constants: K^2 = sum over the columns of K_k^2 (docs/planning.md).
  const double r2 = std::sqrt(2.0), r3 = std::sqrt(3.0);
  // Body-angle columns a_k x (R_B w): |da_k| <= sqrt(m_k) |dq| (m = 0, 1, 2 angles
  // before it), |R_B w| <= W, |d(R_B w)| <= sqrt(L^2 - 1) |dq|.
  auto angles = [&](double w, double lip) {
    const double lw = std::sqrt(lip * lip - 1.0);
    return lw * lw + (w + lw) * (w + lw) + (r2 * w + lw) * (r2 * w + lw);
  };
  const double lw2 = lipschitz_.link2_in_body;  // |dw| <= lw2 |dq2| on link 2
  const double ws2 = l1 + l2;                   // |w - S| on link 2
  const double k_psi1 = r3 * ws2 + lw2, k_theta1 = r3 * ws2 + ws2 + lw2, k_theta2 = r3 * l2 + l2 + r3 * l2;
  lipschitz_.body_jacobian = std::sqrt(angles(wb, lipschitz_.body));
  const double l1_psi1 = r3 * l1 + r2 * l1, l1_theta1 = r3 * l1 + l1 + r2 * l1;
  lipschitz_.link1_jacobian =
      std::sqrt(angles(s + l1, lipschitz_.link1) + l1_psi1 * l1_psi1 + l1_theta1 * l1_theta1);
  lipschitz_.link2_jacobian = std::sqrt(angles(s + l1 + l2, lipschitz_.link2) + k_psi1 * k_psi1 +
                                        k_theta1 * k_theta1 + k_theta2 * k_theta2);
  // In B, joints only: psi1 column e_z x (w - S), theta1 b x (w - S), theta2 b x (w - E).
  const double b_theta1 = ws2 + lw2, b_theta2 = l2 + r3 * l2;
  lipschitz_.link2_in_body_jacobian = std::sqrt(lw2 * lw2 + b_theta1 * b_theta1 + b_theta2 * b_theta2);
}

double TubeCertificate::PairJacobianLipschitz(const CollisionWorld& world, int p) const {
  const CollisionPair& pair = world.pairs().at(static_cast<size_t>(p));
  if (pair.obstacle < 0) return lipschitz_.link2_in_body_jacobian;
  switch (pair.part) {
    case ChaserPart::kBody: return lipschitz_.body_jacobian;
    case ChaserPart::kLink1: return lipschitz_.link1_jacobian;
    case ChaserPart::kLink2: return lipschitz_.link2_jacobian;
  }
  return lipschitz_.link2_jacobian;
}

int TubeCertificate::PartIndex(const CollisionWorld& world, int p) {
  const CollisionPair& pair = world.pairs().at(static_cast<size_t>(p));
  if (pair.obstacle < 0) return 3;  // body/link 2: link 2 relative to the body
  switch (pair.part) {
    case ChaserPart::kBody: return 0;
    case ChaserPart::kLink1: return 1;
    case ChaserPart::kLink2: return 2;
  }
  return 2;
}

std::array<double, 4> TubeCertificate::PartJacobianNorms(const Vector9d& q) const {
  const SatelliteKinematics k = dynamics_.ForwardKinematics(q);
  const SatelliteParameters& c = dynamics_.parameters();
  // J is affine in the point's position along a link (or in the box), so its norm is
  // convex there and largest at an extreme point.
  const auto norm = [&](const Eigen::Vector3d& x, bool arm, bool on_link2, bool joints_only) {
    const Jacobian j = PointJacobian(q, k, x, arm, on_link2);
    // Link 2 relative to the body moves with the joints only (R_B^T is orthogonal).
    return SpectralNorm(joints_only ? Eigen::Matrix3d(j.rightCols<3>() * j.rightCols<3>().transpose())
                                    : Eigen::Matrix3d(j * j.transpose()));
  };
  std::array<double, 4> n{0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d w(((i & 1) ? 0.5 : -0.5) * c.body_length, ((i & 2) ? 0.5 : -0.5) * c.body_width,
                            ((i & 4) ? 0.5 : -0.5) * c.body_height);
    n[0] = std::max(n[0], norm(k.body_position + k.body_rotation * w, false, false, false));
  }
  n[1] = std::max(norm(k.shoulder, true, false, false), norm(k.elbow, true, false, false));
  n[2] = std::max(norm(k.elbow, true, true, false), norm(k.tip, true, true, false));
  n[3] = std::max(norm(k.elbow, true, true, true), norm(k.tip, true, true, true));
  return n;
}

double TubeCertificate::PairJacobianNorm(const CollisionWorld& world, int p, const Vector9d& q) const {
  return PartJacobianNorms(q)[static_cast<size_t>(PartIndex(world, p))];
}

double TubeCertificate::Displacement(const CollisionWorld& world, int p, double jacobian_norm, double rho,
                                     TubeBound bound) const {
  const double global = PairLipschitz(world, p) * rho;
  if (bound == TubeBound::kGlobal) return global;
  return std::min(global, (jacobian_norm + PairJacobianLipschitz(world, p) * rho) * rho);
}

double TubeCertificate::LargestTube(const CollisionWorld& world, int p, double jacobian_norm, double clearance,
                                    TubeBound bound) const {
  if (!(clearance > 0.0)) return 0.0;
  const double global = clearance / PairLipschitz(world, p);
  if (bound == TubeBound::kGlobal) return global;
  // min(f, g) <= c iff f <= c or g <= c: the larger of the two inverses.
  return std::max(global, QuadraticRoot(jacobian_norm, PairJacobianLipschitz(world, p), clearance));
}

double TubeCertificate::PairDisplacement(const CollisionWorld& world, int p, const Vector9d& q, double rho,
                                         TubeBound bound) const {
  return Displacement(world, p, bound == TubeBound::kLocal ? PairJacobianNorm(world, p, q) : 0.0, rho, bound);
}

double TubeCertificate::PairLargestTube(const CollisionWorld& world, int p, const Vector9d& q, double clearance,
                                        TubeBound bound) const {
  return LargestTube(world, p, bound == TubeBound::kLocal ? PairJacobianNorm(world, p, q) : 0.0, clearance, bound);
}

double TubeCertificate::PairLipschitz(const CollisionWorld& world, int p) const {
  const CollisionPair& pair = world.pairs().at(static_cast<size_t>(p));
  if (pair.obstacle < 0) return lipschitz_.link2_in_body;
  switch (pair.part) {
    case ChaserPart::kBody: return lipschitz_.body;
    case ChaserPart::kLink1: return lipschitz_.link1;
    case ChaserPart::kLink2: return lipschitz_.link2;
  }
  return lipschitz_.link2;
}

Eigen::VectorXd TubeCertificate::PairMargins(const CollisionWorld& world, double radius) const {
  Eigen::VectorXd m(static_cast<Eigen::Index>(world.pairs().size()));
  for (Eigen::Index p = 0; p < m.size(); ++p) m[p] = PairLipschitz(world, static_cast<int>(p)) * radius;
  return m;
}

double TubeCertificate::MaxRadius(const FunnelFunction& funnel, double t0, double t1, double dt) {
  if (const FunnelProfile* profile = funnel.profile()) return profile->MaxRadius(t0, t1);
  // Constant and exponential funnels are monotone: the ends bound them (a Custom one
  // is sampled as well).
  double r = std::max(funnel.radius(t0), funnel.radius(t1));
  for (double t = t0; t < t1; t += dt) r = std::max(r, funnel.radius(t));
  return r;
}

namespace {

// The checked times: t_begin + i dt up to the spline's end (the last one at the end).
int SampleCount(const QuinticSpline& reference, double dt) {
  return static_cast<int>(std::ceil((reference.end_time() - reference.start_time()) / dt));
}

}  // namespace

CertificateResult TubeCertificate::Certify(const CollisionWorld& world, const QuinticSpline& reference,
                                           const FunnelFunction& funnel, double horizon, double dt,
                                           TubeBound bound, double reserve) const {
  if (reference.size() != 9) throw std::invalid_argument("TubeCertificate::Certify: the reference must have 9 elements");
  if (!(dt > 0.0)) throw std::invalid_argument("TubeCertificate::Certify: dt must be > 0");
  CertificateResult out;
  out.lipschitz = lipschitz_;
  out.bound = bound;
  out.t_begin = reference.start_time();
  out.t_end = std::max(reference.end_time(), horizon);
  out.dt = dt;
  out.certified = true;
  out.min_slack = std::numeric_limits<double>::infinity();
  const double t_spline_end = reference.end_time();
  const int n = SampleCount(reference, dt);
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(t_spline_end, out.t_begin + i * dt);
    const bool last = i == n;
    // From the end of the spline to the horizon the reference holds still.
    const double t_next = last ? std::max(t_spline_end, horizon) : std::min(t_spline_end, t + dt);
    const CertificateSample smp = CheckSample(world, reference, funnel, t, t_next, last, bound, reserve);
    const double worst = smp.distance - smp.needed;
    if (worst < out.min_slack) {
      out.min_slack = worst;
      out.min_slack_time = t;
    }
    // FCL's distances are accurate to about 1e-6 m: demand that much slack on top.
    if (out.certified && !(worst > kDistanceAccuracy)) {
      out.certified = false;
      out.failure_time = t;
      out.failure_pair = world.pairs()[smp.pair].name;
      out.failure_distance = smp.distance;
      out.failure_needed = smp.needed;
    }
    out.samples.push_back(smp);
  }
  return out;
}

CertificateSample TubeCertificate::CheckSample(const CollisionWorld& world, const QuinticSpline& reference,
                                               const FunnelFunction& funnel, double t, double t_next, bool hold,
                                               TubeBound bound, double reserve) const {
  Eigen::VectorXd y(9), yd(9), ydd(9);
  reference.Evaluate(t, y, yd, ydd);
  CertificateSample smp;
  smp.t = t;
  smp.radius = MaxRadius(funnel, t, t_next, 0.01);
  if (!hold) {
    const double h = t_next - t;
    double acc = 0.0;
    for (int k = reference.PieceIndex(t); k <= reference.PieceIndex(t_next); ++k) {
      acc = std::max(acc, reference.SecondDerivativeNormBound(k));
    }
    smp.motion = h * (yd.norm() + 0.5 * acc * h);  // Taylor, with |y''| <= acc on the step
  }
  std::vector<PairDistance> d;
  const Vector9d q(y);
  world.Distances(q, &d);
  smp.clearance = std::numeric_limits<double>::infinity();
  smp.largest_radius = std::numeric_limits<double>::infinity();
  double worst = std::numeric_limits<double>::infinity();
  const std::array<double, 4> norms = bound == TubeBound::kLocal ? PartJacobianNorms(q) : std::array<double, 4>{};
  for (int p = 0; p < static_cast<int>(d.size()); ++p) {
    smp.clearance = std::min(smp.clearance, d[p].distance);
    const double a = norms[static_cast<size_t>(PartIndex(world, p))];
    const double needed = Displacement(world, p, a, smp.radius + smp.motion, bound);
    if (d[p].distance - needed < worst) {
      worst = d[p].distance - needed;
      smp.pair = p;
      smp.distance = d[p].distance;
      smp.needed = needed;
    }
    const double tube = LargestTube(world, p, a, d[p].distance - kDistanceAccuracy - reserve, bound);
    smp.largest_radius = std::min(smp.largest_radius, std::max(0.0, tube - smp.motion));
  }
  return smp;
}

}  // namespace safedock
