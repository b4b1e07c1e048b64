#include "safedock/planning/tube_certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safedock/common/format.h"

namespace safedock {

namespace {

constexpr double kDistanceAccuracy = 2e-6;  // [m], FCL's (libccd GJK) distance accuracy

}  // namespace

std::string CertificateResult::Summary() const {
  if (certified) {
    return "certified on [" + FormatForMessage(t_begin) + ", " + FormatForMessage(t_end) + "] s: smallest slack " + FormatForMessage(min_slack) +
           " m at t = " + FormatForMessage(min_slack_time) + " s";
  }
  return "NOT certified: first failure at t = " + FormatForMessage(failure_time) + " s, " + failure_pair + ": clearance " +
         FormatForMessage(failure_distance) + " m <= needed " + FormatForMessage(failure_needed) + " m";
}

TubeCertificate::TubeCertificate(const SatelliteParameters& p) {
  p.Validate();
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
  double r = funnel.radius(t1);
  for (double t = t0; t < t1; t += dt) r = std::max(r, funnel.radius(t));
  return r;
}

CertificateResult TubeCertificate::Certify(const CollisionWorld& world, const QuinticSpline& reference,
                                           const FunnelFunction& funnel, double horizon, double dt) const {
  if (reference.size() != 9) throw std::invalid_argument("TubeCertificate::Certify: the reference must have 9 elements");
  if (!(dt > 0.0)) throw std::invalid_argument("TubeCertificate::Certify: dt must be > 0");
  CertificateResult out;
  out.lipschitz = lipschitz_;
  out.t_begin = reference.start_time();
  out.t_end = std::max(reference.end_time(), horizon);
  out.dt = dt;
  out.certified = true;
  out.min_slack = std::numeric_limits<double>::infinity();
  const int pairs = static_cast<int>(world.pairs().size());
  Eigen::VectorXd lip(pairs);
  for (int p = 0; p < pairs; ++p) lip[p] = PairLipschitz(world, p);
  Eigen::VectorXd y(9), yd(9), ydd(9);
  std::vector<PairDistance> d;
  const double t_spline_end = reference.end_time();
  const int n = static_cast<int>(std::ceil((t_spline_end - out.t_begin) / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(t_spline_end, out.t_begin + i * dt);
    const bool last = i == n;
    double t_next = std::min(t_spline_end, t + dt);
    double radius = std::max(funnel.radius(t), funnel.radius(t_next));
    double motion = 0.0;  // bound on |y_ref(tau) - y_ref(t)| for tau in [t, t_next]
    reference.Evaluate(t, y, yd, ydd);
    if (last) {
      // From the end of the spline to the horizon the reference holds still.
      radius = MaxRadius(funnel, t_spline_end, std::max(t_spline_end, horizon), dt);
    } else {
      const double h = t_next - t;
      double acc = 0.0;
      for (int k = reference.PieceIndex(t); k <= reference.PieceIndex(t_next); ++k) {
        acc = std::max(acc, reference.SecondDerivativeNormBound(k));
      }
      motion = h * (yd.norm() + 0.5 * acc * h);  // Taylor, with |y''| <= acc on the step
    }
    world.Distances(Vector9d(y), &d);
    CertificateSample smp;
    smp.t = t;
    smp.radius = radius;
    smp.clearance = std::numeric_limits<double>::infinity();
    double worst = std::numeric_limits<double>::infinity();
    for (int p = 0; p < pairs; ++p) {
      smp.clearance = std::min(smp.clearance, d[p].distance);
      const double needed = lip[p] * (radius + motion);
      const double slack = d[p].distance - needed;
      if (slack < worst) {
        worst = slack;
        smp.pair = p;
        smp.distance = d[p].distance;
        smp.needed = needed;
      }
    }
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

}  // namespace safedock
