// Time-varying (shaped) funnels and the local tube bound: the certificate passes just
// inside and fails just outside known cases, the local bound holds for random
// configurations (and its Jacobian matches finite differences), the shaped funnel of
// the default plan is certified and its tube is collision free by independent
// distances, and the closed loop on it never leaves the funnel or collides.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include <Eigen/SVD>
#include <catch2/catch.hpp>

#include "safedock/common/atomic_file.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/planning/funnel_shaping.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/planning/tube_certificate.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "tests/planning/independent_geometry.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

using test::StaticCase;

// Index of the pair named `name`.
int PairIndex(const CollisionWorld& world, const std::string& name) {
  for (size_t p = 0; p < world.pairs().size(); ++p) {
    if (world.pairs()[p].name == name) return static_cast<int>(p);
  }
  FAIL("no pair " << name);
  return -1;
}

// A funnel of radius `tight` everywhere except a smootherstep bump to `peak` at the
// knot t = 5.025 s, between the certificate's samples 5.00 and 5.05 (dt = 0.05).
FunnelFunction BumpFunnel(double tight, double peak) {
  return FunnelFunction::Profile(
      FunnelProfile({0.0, 4.0, 5.025, 6.0, 10.0}, {1.0 / tight, 1.0 / tight, 1.0 / peak, 1.0 / tight, 1.0 / tight}));
}

TEST_CASE("Time-varying certificate: a radius peak between two samples passes at 0.999, fails at 1.001 of critical") {
  const double c = 0.2;
  const StaticCase k(c);
  const CollisionWorld world(k.scene);
  const TubeCertificate cert(k.scene.chaser);
  const double l2 = cert.lipschitz().link2;
  const double critical = c / l2;  // the global bound's radius for clearance c (FCL: c to 1e-6 m)
  const double tight = 0.1 * critical;
  // Only at the knot does the funnel reach its peak: at the samples either side it is
  // 0.13 % narrower, so sampling the ends alone would pass the 1.001 case.
  CHECK(1.0 / BumpFunnel(tight, 1.001 * critical).phi(5.0) < critical);
  {
    const CertificateResult r = cert.Certify(world, *k.reference, BumpFunnel(tight, 0.999 * critical), 10.0, 0.05);
    INFO(r.Summary());
    CHECK(r.certified);
    CHECK(r.min_slack == Approx(0.001 * c).margin(3e-6));
    CHECK(r.min_slack_time == Approx(5.0));
  }
  {
    const CertificateResult r = cert.Certify(world, *k.reference, BumpFunnel(tight, 1.001 * critical), 10.0, 0.05);
    INFO(r.Summary());
    REQUIRE_FALSE(r.certified);
    CHECK(r.failure_time == Approx(5.0));
    CHECK(r.failure_pair == "link2/box");
    CHECK(r.failure_needed == Approx(l2 * 1.001 * critical).epsilon(1e-12));
  }
}

// Spectral norm of the central-difference Jacobian of point `which` (0 shoulder,
// 1 elbow, 2 tip) by forward kinematics, independent of the certificate's formulas.
double FiniteDifferenceJacobianNorm(const SatelliteDynamics& dyn, const Vector9d& q, int which, bool joints_in_body) {
  Eigen::Matrix<double, 3, 9> j;
  const auto point = [&](const Vector9d& x) {
    const SatelliteKinematics k = dyn.ForwardKinematics(x);
    const Eigen::Vector3d p = which == 0 ? k.shoulder : (which == 1 ? k.elbow : k.tip);
    return joints_in_body ? Eigen::Vector3d(k.body_rotation.transpose() * (p - k.body_position)) : p;
  };
  for (int i = 0; i < 9; ++i) {
    Vector9d a = q, b = q;
    a[i] += 1e-6;
    b[i] -= 1e-6;
    j.col(i) = (point(a) - point(b)) / 2e-6;
  }
  if (joints_in_body) j.leftCols<6>().setZero();
  return Eigen::JacobiSVD<Eigen::Matrix<double, 3, 9>>(j).singularValues()[0];
}

TEST_CASE("Local bound: the Jacobian norm matches finite differences, the displacement bound holds, never above global") {
  const Scene scene = DefaultDockingScene();
  const CollisionWorld world(scene);
  const TubeCertificate cert(scene.chaser);
  const SatelliteDynamics dyn(scene.chaser);
  const int link2 = PairIndex(world, "link2/target_body"), link1 = PairIndex(world, "link1/target_body");
  const int body = PairIndex(world, "body/target_body"), in_body = PairIndex(world, "body/link2");
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double tightest = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    Vector9d q0;
    for (int j = 0; j < 9; ++j) q0[j] = (j < 3 ? 1.0 : (j < 6 ? 0.4 : 3.0)) * u(rng);
    INFO("trial " << trial);
    CHECK(cert.PairJacobianNorm(world, link2, q0) ==
          Approx(std::max(FiniteDifferenceJacobianNorm(dyn, q0, 1, false), FiniteDifferenceJacobianNorm(dyn, q0, 2, false)))
              .epsilon(1e-6));
    CHECK(cert.PairJacobianNorm(world, link1, q0) ==
          Approx(std::max(FiniteDifferenceJacobianNorm(dyn, q0, 0, false), FiniteDifferenceJacobianNorm(dyn, q0, 1, false)))
              .epsilon(1e-6));
    CHECK(cert.PairJacobianNorm(world, in_body, q0) ==
          Approx(std::max(FiniteDifferenceJacobianNorm(dyn, q0, 1, true), FiniteDifferenceJacobianNorm(dyn, q0, 2, true)))
              .epsilon(1e-6));
    Vector9d e;
    for (int j = 0; j < 9; ++j) e[j] = u(rng);
    const double rho = (trial % 2 ? 0.02 : 0.3) * std::abs(u(rng)) + 1e-4;
    e *= rho / e.norm();
    const SatelliteKinematics a = dyn.ForwardKinematics(q0), b = dyn.ForwardKinematics(q0 + e);
    Vector9d q_joints = q0;  // body held: link 2 relative to the body
    q_joints.tail<3>() += e.tail<3>();
    const SatelliteKinematics c = dyn.ForwardKinematics(q_joints);
    double moved2 = 0.0, moved1 = 0.0, moved_in_body = 0.0, moved_body = 0.0;
    for (int i = 0; i <= 20; ++i) {
      const double s = i / 20.0;
      moved1 = std::max(moved1, ((a.shoulder + s * (a.elbow - a.shoulder)) - (b.shoulder + s * (b.elbow - b.shoulder))).norm());
      moved2 = std::max(moved2, ((a.elbow + s * (a.tip - a.elbow)) - (b.elbow + s * (b.tip - b.elbow))).norm());
      moved_in_body = std::max(moved_in_body, ((a.elbow + s * (a.tip - a.elbow)) - (c.elbow + s * (c.tip - c.elbow))).norm());
    }
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d w(((corner & 1) ? 0.5 : -0.5), ((corner & 2) ? 0.25 : -0.25), ((corner & 4) ? 0.25 : -0.25));
      moved_body = std::max(moved_body, ((a.body_position + a.body_rotation * w) - (b.body_position + b.body_rotation * w)).norm());
    }
    const double bound2 = cert.PairDisplacement(world, link2, q0, rho, TubeBound::kLocal);
    CHECK(moved2 <= bound2 + 1e-12);
    CHECK(moved1 <= cert.PairDisplacement(world, link1, q0, rho, TubeBound::kLocal) + 1e-12);
    CHECK(moved_body <= cert.PairDisplacement(world, body, q0, rho, TubeBound::kLocal) + 1e-12);
    CHECK(moved_in_body <= cert.PairDisplacement(world, in_body, q0, e.tail<3>().norm(), TubeBound::kLocal) + 1e-12);
    CHECK(bound2 <= cert.PairDisplacement(world, link2, q0, rho, TubeBound::kGlobal));
    if (rho < 0.03) tightest = std::max(tightest, moved2 / bound2);
    // The inverse: the largest tube for a clearance gives back that clearance.
    const double tube = cert.PairLargestTube(world, link2, q0, bound2, TubeBound::kLocal);
    CHECK(tube == Approx(rho).epsilon(1e-9));
  }
  CHECK(tightest > 0.5);  // not vacuous for small tubes: the sampled worst case is close
}

TEST_CASE("Local certificate: passes at 0.99 and fails at 1.01 of the local bound's critical radius") {
  const double c = 0.2;
  const StaticCase k(c);
  const CollisionWorld world(k.scene);
  const TubeCertificate cert(k.scene.chaser);
  const SatelliteDynamics dyn(k.scene.chaser);
  // Independently: a from finite differences, K from the documented constant.
  const Vector9d q0 = Vector9d::Zero();
  const double a = std::max(FiniteDifferenceJacobianNorm(dyn, q0, 1, false), FiniteDifferenceJacobianNorm(dyn, q0, 2, false));
  const double kj = cert.lipschitz().link2_jacobian;
  const double critical = (-a + std::sqrt(a * a + 4.0 * kj * c)) / (2.0 * kj);  // (a + K r) r = c
  REQUIRE(critical > 1.1 * c / cert.lipschitz().link2);  // wider than the global bound allows
  {
    const CertificateResult r =
        cert.Certify(world, *k.reference, FunnelFunction::Constant(1.0 / (0.99 * critical)), 10.0, 0.05, TubeBound::kLocal);
    INFO(r.Summary());
    CHECK(r.certified);
    const CertificateResult global =
        cert.Certify(world, *k.reference, FunnelFunction::Constant(1.0 / (0.99 * critical)), 10.0, 0.05);
    CHECK_FALSE(global.certified);
  }
  {
    const double radius = 1.01 * critical;
    const CertificateResult r =
        cert.Certify(world, *k.reference, FunnelFunction::Constant(1.0 / radius), 10.0, 0.05, TubeBound::kLocal);
    INFO(r.Summary());
    REQUIRE_FALSE(r.certified);
    CHECK(r.failure_pair == "link2/box");
    CHECK(r.failure_time == 0.0);
    CHECK(r.failure_needed == Approx((a + kj * radius) * radius).epsilon(1e-6));
  }
}

// Plans the default reference with a shaped funnel (the default options).
ReferencePlan ShapedPlan(const CollisionWorld& world, ReferencePlanOptions* options) {
  options->funnel = FunnelFunction::Constant(30.0);
  options->shaping = FunnelShapingOptions{};
  return PlanReference(world, *options);
}

TEST_CASE("ShapeFunnel: the default plan's shaped funnel is certified, in its class, and its tube is collision free") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  const ReferencePlan plan = ShapedPlan(world, &options);
  INFO(plan.certificate.Summary());
  REQUIRE(plan.certificate.certified);
  const FunnelProfile* p = plan.funnel.profile();
  REQUIRE(p != nullptr);
  const FunnelShapingOptions& o = *options.shaping;
  CHECK(p->min_phi() >= o.min_phi);
  CHECK(p->max_phi() <= o.max_phi);
  CHECK(p->max_log_rate_bound() <= o.max_log_rate * (1 + 1e-12));
  CHECK(p->max_phi() > 2.0 * p->min_phi());  // shaped: wide where clear, tight near the target
  // The reserve is kept: every sample's slack at least extra_margin (less FCL's 2e-6 m).
  CHECK(plan.certificate.min_slack >= o.extra_margin - 1e-9);
  // Widening by 10 % anywhere near the binding time breaks it (the shape is not slack).
  const double tb = plan.certificate.min_slack_time;
  std::vector<double> wider = p->phis();
  for (size_t j = 0; j < wider.size(); ++j) {
    if (std::abs(p->times()[j] - tb) <= 1.0) wider[j] /= 1.5;
  }
  const TubeCertificate cert(world.scene().chaser);
  const CertificateResult widened = cert.Certify(world, *plan.smoothing.spline, FunnelFunction::Profile(FunnelProfile(p->times(), wider)),
                                                 30.0, 0.01, TubeBound::kLocal);
  CHECK_FALSE(widened.certified);

  // Soundness, independently: outputs inside the shaped funnel at random times never
  // come closer than 0 to anything (independent distances).
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd y(9), yd(9), ydd(9);
  double worst = 1e9;
  for (int trial = 0; trial < 3000; ++trial) {
    const double t = 15.0 * (u(rng) + 1.0);
    plan.smoothing.spline->Evaluate(t, y, yd, ydd);
    Vector9d e;
    for (int j = 0; j < 9; ++j) e[j] = u(rng);
    e *= plan.funnel.radius(t) * std::pow(std::abs(u(rng)), 0.1) / e.norm();
    worst = std::min(worst, test::CheckedPairsLowerBound(world.scene(), world.dynamics(), Vector9d(y) + e, 200));
  }
  INFO("smallest independent clearance inside the shaped tube " << worst << " m");
  CHECK(worst > 0.0);
}

TEST_CASE("ShapeFunnel refuses options out of range, naming them") {
  const StaticCase k(0.2);
  const CollisionWorld world(k.scene);
  const TubeCertificate cert(k.scene.chaser);
  const auto fails = [&](FunnelShapingOptions o, const std::string& message) {
    CHECK_THROWS_WITH(ShapeFunnel(world, *k.reference, cert, 10.0, o), Catch::Contains(message));
  };
  FunnelShapingOptions o;
  o.max_phi = 1.0;
  fails(o, "max_phi = 1 is out of range, expected min_phi <= max_phi < inf");
  o = {};
  o.max_log_rate = 0.0;
  fails(o, "max_log_rate = 0 is out of range");
  o = {};
  o.knot_spacing = std::numeric_limits<double>::quiet_NaN();
  fails(o, "knot_spacing = nan is out of range");
  o = {};
  o.extra_margin = -0.01;
  fails(o, "extra_margin = -0.01 is out of range");
  CHECK_THROWS_WITH(ShapeFunnel(world, *k.reference, cert, -1.0, FunnelShapingOptions{}),
                    Catch::Contains("horizon = -1 is out of range"));
  // In range: a static reference 0.2 m below a box gets a constant shaped funnel, its
  // radius the largest the bound accepts with the reserve: (0.2 - 0.02 - 2e-6) / ... (local).
  const FunnelProfile p = ShapeFunnel(world, *k.reference, cert, 10.0, FunnelShapingOptions{});
  CHECK(p.max_phi() == Approx(p.min_phi()).epsilon(1e-12));
  const Vector9d q0 = Vector9d::Zero();
  const int link2 = PairIndex(world, "link2/box");
  CHECK(cert.PairDisplacement(world, link2, q0, 1.0 / p.min_phi(), TubeBound::kLocal) ==
        Approx(0.2 - 0.02).margin(3e-6));
}

TEST_CASE("PlanReference with a given time-varying funnel: the spline keeps each time's tube, and is certified") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  // Wide (radius 1/12) while the arm is far from the target, tight (1/30) from 12 s on.
  options.funnel = FunnelFunction::Profile(FunnelProfile({0.0, 6.0, 12.0}, {12.0, 12.0, 30.0}));
  const ReferencePlan plan = PlanReference(world, options);
  INFO(plan.certificate.Summary());
  CHECK(plan.certificate.certified);
  const TubeCertificate cert(world.scene().chaser);
  const double l2 = cert.lipschitz().link2;
  CHECK(plan.margins.maxCoeff() == Approx(l2 / 30.0 + options.extra_margin).epsilon(1e-12));  // the path: tightest tube
  // Link 2's clearance, independently, against its time-varying margin L2 r(t) + extra.
  const Scene& scene = world.scene();
  Eigen::VectorXd y(9), yd(9), ydd(9);
  double worst = 1e9, wide_needed = 0.0;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * 1e-2;
    plan.smoothing.spline->Evaluate(t, y, yd, ydd);
    const SatelliteKinematics k = world.dynamics().ForwardKinematics(Vector9d(y));
    double d = 1e9;
    for (int o = 0; o < static_cast<int>(scene.obstacles.size()); ++o) {
      const auto f = [&](const Eigen::Vector3d& x) { return test::PointObstacleDistance(scene, o, x); };
      d = std::min(d, test::CapsuleDistanceLowerBound(k.link2_capsule.a, k.link2_capsule.b, scene.chaser.link_radius, f, 1000));
    }
    const double needed = l2 * options.funnel.radius(t) + options.extra_margin;
    wide_needed = std::max(wide_needed, needed);
    worst = std::min(worst, d - needed);
  }
  INFO("link 2's smallest slack to its time-varying margin " << worst << " m");
  CHECK(worst >= -5e-4);
  CHECK(wide_needed > plan.margins.maxCoeff() + 0.2);  // more than the path's margin: the smoother enforced it
}

TEST_CASE("Closed loop on the shaped funnel: random policy, 20 seeds, inside the funnel, never colliding") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  const ReferencePlan plan = ShapedPlan(world, &options);
  REQUIRE(plan.certificate.certified);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("safedock_shaped_reference_" + std::to_string(::getpid()) + ".yaml")).string();
  WriteFileAtomically(path, ReferencePlanYaml(plan, world, options));
  DockingScenario scenario;
  scenario.reference = path;
  scenario.funnel.kind = FunnelSpec::Kind::kProfile;
  scenario.funnel.profile = std::make_shared<const FunnelProfile>(*plan.funnel.profile());
  scenario.horizon = 30.0;
  scenario.log_period = 0.02;
  const auto policy = std::make_shared<UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper);
  const DockingDiagram docking = MakeDockingDiagram(scenario, policy);
  const auto& columns = DockingDiagram::LogColumns();
  const int ref0 = static_cast<int>(std::find(columns.begin(), columns.end(), "x_ref") - columns.begin());
  // The rate bound's consequence (docs/control.md): while |e2| < 1, |e1| <= x*(kappa),
  // x / (1 - x^2) = kappa x + 1, found here by bisection.
  const double kappa = plan.funnel.profile()->max_log_rate_bound();
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double x = 0.5 * (lo + hi);
    (x / (1.0 - x * x) > kappa * x + 1.0 ? hi : lo) = x;
  }
  double worst_clearance = 1e9, worst_ratio = 0.0, worst_e1 = 0.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const DockingEpisodeResult r = RunDockingEpisode(docking, seed);
    INFO("seed " << seed << ": " << r.violation_message);
    REQUIRE_FALSE(r.violated);
    CHECK(r.end_time == scenario.horizon);
    CHECK(r.max_e1_norm <= hi + 1e-3);
    worst_e1 = std::max(worst_e1, r.max_e1_norm);
    for (int i = 0; i < r.log.num_samples(); ++i) {
      const auto v = r.log.value(i);
      const Vector9d q = v.head<9>();
      const double t = i * scenario.log_period;
      worst_ratio = std::max(worst_ratio, (q - Vector9d(v.segment<9>(ref0))).norm() / plan.funnel.radius(t));
      worst_clearance = std::min(worst_clearance, test::CheckedPairsLowerBound(world.scene(), world.dynamics(), q, 100));
    }
  }
  std::remove(path.c_str());
  INFO("worst |e| / radius " << worst_ratio << ", smallest independent clearance " << worst_clearance << " m, max |e1| "
                              << worst_e1 << " <= x*(" << kappa << ") = " << hi);
  CHECK(worst_ratio < 1.0);
  CHECK(worst_clearance > 0.0);
}

}  // namespace
}  // namespace safedock
