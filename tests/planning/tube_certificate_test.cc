// TubeCertificate: its Lipschitz bounds hold (sampled independently), a known case
// passes and fails exactly where the bound says, and a certified plan survives
// random outputs inside the funnel (independent distances).
#include "safedock/planning/tube_certificate.h"

#include <catch2/catch.hpp>

#include <limits>
#include <random>

#include "safedock/planning/reference_planner.h"
#include "tests/planning/independent_geometry.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

// Points of the three chaser parts at q: body box corners, and 21 points along each link axis.
std::vector<std::vector<Eigen::Vector3d>> PartPoints(const SatelliteDynamics& dyn, const Vector9d& q) {
  const SatelliteKinematics k = dyn.ForwardKinematics(q);
  const SatelliteParameters& p = dyn.parameters();
  std::vector<std::vector<Eigen::Vector3d>> pts(3);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d x(((c & 1) ? 0.5 : -0.5) * p.body_length, ((c & 2) ? 0.5 : -0.5) * p.body_width,
                            ((c & 4) ? 0.5 : -0.5) * p.body_height);
    pts[0].push_back(k.body_position + k.body_rotation * x);
  }
  for (int i = 0; i <= 20; ++i) {
    pts[1].push_back(k.shoulder + (k.elbow - k.shoulder) * (i / 20.0));
    pts[2].push_back(k.elbow + (k.tip - k.elbow) * (i / 20.0));
  }
  return pts;
}

TEST_CASE("TubeCertificate: the Lipschitz bounds hold for random configurations and errors") {
  const SatelliteDynamics dyn;
  const TubeCertificate cert;
  const TubeLipschitz& L = cert.lipschitz();
  // Their values for the seed's parameters (docs/planning.md): |S| = sqrt(0.4^2 + 0.25^2).
  const double s = std::sqrt(0.4 * 0.4 + 0.25 * 0.25);
  CHECK(L.link2 == Approx(std::sqrt(1.0 + 3.0 * (s + 2.0) * (s + 2.0) + 8.0 + 1.0)).epsilon(1e-15));
  CHECK(L.link2_in_body == Approx(3.0).epsilon(1e-15));
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double tightest[3] = {0, 0, 0};
  for (int trial = 0; trial < 2000; ++trial) {
    Vector9d q, e;
    for (int j = 0; j < 9; ++j) q[j] = (j < 3 ? 1.0 : (j < 6 ? 0.4 : 3.0)) * u(rng);
    for (int j = 0; j < 9; ++j) e[j] = u(rng);
    e *= (trial % 2 ? 0.01 : 0.4) * std::abs(u(rng)) / e.norm();
    const auto a = PartPoints(dyn, q), b = PartPoints(dyn, q + e);
    const double bound[3] = {L.body, L.link1, L.link2};
    for (int part = 0; part < 3; ++part) {
      for (size_t i = 0; i < a[part].size(); ++i) {
        const double moved = (a[part][i] - b[part][i]).norm();
        CHECK(moved <= bound[part] * e.norm() + 1e-12);
        tightest[part] = std::max(tightest[part], moved / (bound[part] * e.norm()));
      }
    }
    // Link 2 relative to the body (in B): only the joints count.
    Vector9d qb = q + e;
    qb.head<6>() = q.head<6>();
    const auto c = PartPoints(dyn, qb);
    for (size_t i = 0; i < c[2].size(); ++i) {
      CHECK((a[2][i] - c[2][i]).norm() <= L.link2_in_body * e.tail<3>().norm() + 1e-12);
    }
  }
  // Not vacuous: the sampled worst case reaches a fair share of each bound.
  CHECK(tightest[0] > 0.4);
  CHECK(tightest[1] > 0.4);
  CHECK(tightest[2] > 0.4);
}

using test::StaticCase;

TEST_CASE("TubeCertificate: a known case passes below the bound's radius and fails above it, with both numbers") {
  const double c = 0.2;
  const StaticCase k(c);
  const CollisionWorld world(k.scene);
  const TubeCertificate cert(k.scene.chaser);
  const double l2 = cert.lipschitz().link2;
  {
    const CertificateResult r = cert.Certify(world, *k.reference, FunnelFunction::Constant(l2 / (0.9 * c)), 10.0, 0.05);
    INFO(r.Summary());
    CHECK(r.certified);
    CHECK(r.min_slack == Approx(0.1 * c).margin(2e-6));  // c - l2 * 0.9 c / l2
  }
  {
    const double radius = 1.1 * c / l2;
    const CertificateResult r = cert.Certify(world, *k.reference, FunnelFunction::Constant(1.0 / radius), 10.0, 0.05);
    INFO(r.Summary());
    REQUIRE_FALSE(r.certified);
    CHECK(r.failure_time == 0.0);
    CHECK(r.failure_pair == "link2/box");
    CHECK(r.failure_distance == Approx(c).margin(2e-6));         // FCL's accuracy
    CHECK(r.failure_needed == Approx(l2 * radius).epsilon(1e-12));
    CHECK_THAT(r.Summary(), Catch::Contains("NOT certified") && Catch::Contains("link2/box"));
  }
}

TEST_CASE("PlanReference: an infinite or non-positive duration or horizon or step is refused before planning") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  options.funnel = FunnelFunction::Constant(30.0);
  options.smoother.duration = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(PlanReference(world, options),
                    Catch::Contains("smoother.duration = inf is out of range, expected 0 < smoother.duration < inf"));
  options.smoother.duration = 30.0;
  options.horizon = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(PlanReference(world, options), Catch::Contains("horizon = inf is out of range"));
  options.horizon = 0.0;
  options.certificate_dt = 0.0;
  CHECK_THROWS_AS(PlanReference(world, options), std::invalid_argument);
}

TEST_CASE("TubeCertificate: the planned default reference is certified for phi = 30, not for the seed's phi = 8/pi") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  options.funnel = FunnelFunction::Constant(30.0);
  const ReferencePlan plan = PlanReference(world, options);
  INFO(plan.certificate.Summary());
  REQUIRE(plan.certificate.certified);
  const TubeCertificate cert;
  const CertificateResult seed =
      cert.Certify(world, *plan.smoothing.spline, FunnelFunction::Constant(8.0 / 3.14159265358979323846), 30.0);
  CHECK_FALSE(seed.certified);
  CHECK(seed.failure_time == 0.0);  // a 0.39 radius tube needs about 2 m of clearance for link 2
  CHECK(seed.failure_needed > 1.5);

  // Soundness, independently: outputs drawn inside the funnel (|e| < 1/30) at random
  // times never come closer than 0 to anything (independent distances).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd y(9), yd(9), ydd(9);
  const Scene& scene = world.scene();
  double worst = 1e9;
  for (int trial = 0; trial < 3000; ++trial) {
    const double t = 15.0 * (u(rng) + 1.0);
    plan.smoothing.spline->Evaluate(t, y, yd, ydd);
    Vector9d e;
    for (int j = 0; j < 9; ++j) e[j] = u(rng);
    e *= (1.0 / 30.0) * std::pow(std::abs(u(rng)), 0.1) / e.norm();
    worst = std::min(worst, test::CheckedPairsLowerBound(scene, world.dynamics(), Vector9d(y) + e, 200));
  }
  INFO("smallest independent clearance inside the tube " << worst << " m");
  CHECK(worst > 0.0);
}

}  // namespace
}  // namespace safedock
