// CollisionWorld (FCL) against independent closed-form distances: the pair list,
// signed distances, nearest points and analytic distance gradients.
#include "safedock/planning/collision_world.h"

#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "tests/planning/independent_geometry.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

Scene RotatedScene() {
  Scene s = DefaultDockingScene();
  s.target_pose << 1.0, 1.5, 0.6, 0.2, -0.3, 0.5;
  s.obstacles[0].rpy = Eigen::Vector3d(0.3, 0.1, -0.2);
  s.obstacles[3].rpy = Eigen::Vector3d(0.7, 0.0, 0.4);  // a tilted cylinder
  return s;
}

TEST_CASE("CollisionWorld: the spec's pair list (body-link1 and link1-link2 adjacent, not checked)") {
  const CollisionWorld world(DefaultDockingScene());
  std::set<std::string> names;
  for (const auto& p : world.pairs()) names.insert(p.name);
  CHECK(names.size() == world.pairs().size());
  CHECK(world.pairs().size() == 1 + 3 * 4);
  CHECK(names.count("body/link2"));
  CHECK(names.count("link1/antenna"));
  CHECK(names.count("body/target_body"));
  CHECK_FALSE(names.count("body/link1"));
  CHECK_FALSE(names.count("link1/link2"));
}

TEST_CASE("CollisionWorld: link distances equal the independent ones, and nearest points lie on both surfaces") {
  // Tolerances: the independent value is bracketed by [lower, upper] of a 2000-point
  // axis sampling (bracket width <= 0.5 mm); FCL's (libccd GJK) distances are
  // accurate to about 1e-6 m whatever tolerance is requested, hence 2e-6 m.
  for (const Scene& scene : {DefaultDockingScene(), RotatedScene()}) {
    const CollisionWorld world(scene);
    const SatelliteDynamics& dyn = world.dynamics();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-3.14159, 3.14159);
    int checked = 0;
    std::vector<PairDistance> d;
    for (int trial = 0; trial < 200; ++trial) {
      Vector9d q = Vector9d::Zero();
      for (int j = 0; j < 6; ++j) q[j] = 0.05 * u(rng);
      for (int j = 6; j < 9; ++j) q[j] = u(rng);
      world.Distances(q, &d);
      const SatelliteKinematics k = dyn.ForwardKinematics(q);
      for (size_t p = 0; p < world.pairs().size(); ++p) {
        const CollisionPair& pair = world.pairs()[p];
        if (pair.part == ChaserPart::kBody && pair.obstacle >= 0) continue;  // box-box: covered below
        const Capsule& c = (pair.obstacle < 0 || pair.part == ChaserPart::kLink2) ? k.link2_capsule : k.link1_capsule;
        std::function<double(const Eigen::Vector3d&)> f;
        const SatelliteParameters& prm = scene.chaser;
        const Eigen::Vector3d size(prm.body_length, prm.body_width, prm.body_height);
        if (pair.obstacle < 0) {
          f = [&](const Eigen::Vector3d& x) { return test::PointBoxDistance(x, k.body_position, k.body_rotation, size); };
        } else {
          f = [&](const Eigen::Vector3d& x) { return test::PointObstacleDistance(scene, pair.obstacle, x); };
        }
        double upper = 0.0;
        const double lower = test::CapsuleDistanceLowerBound(c.a, c.b, c.radius, f, 2000, &upper);
        if (upper <= 0.0) continue;  // penetration: tested separately
        INFO(pair.name << " q = " << q.transpose());
        CHECK(d[p].distance >= lower - 2e-6);
        CHECK(d[p].distance <= upper + 2e-6);
        // Nearest points: on the capsule surface and on the other body's surface.
        const Eigen::Vector3d axis = (c.b - c.a).normalized();
        const Eigen::Vector3d on_part = pair.obstacle < 0 ? d[p].point_on_other : d[p].point_on_part;
        const Eigen::Vector3d on_other = pair.obstacle < 0 ? d[p].point_on_part : d[p].point_on_other;
        const double s2 = std::clamp((on_part - c.a).dot(axis), 0.0, (c.b - c.a).norm());
        CHECK(std::abs((on_part - (c.a + s2 * axis)).norm() - c.radius) < 2e-6);
        CHECK(std::abs(f(on_other)) < 2e-6);
        CHECK(std::abs((d[p].point_on_other - d[p].point_on_part).norm() - d[p].distance) < 2e-6);
        ++checked;
      }
    }
    CHECK(checked > 1000);
  }
}

TEST_CASE("CollisionWorld: body-obstacle distances agree with corner and bounding-sphere bounds") {
  // The chaser body box is convex: the box-box distance is at most the smallest
  // corner-to-obstacle distance and at least that of the bounding sphere.
  const Scene scene = RotatedScene();
  const CollisionWorld world(scene);
  const SatelliteParameters& p = scene.chaser;
  std::vector<PairDistance> d;
  Vector9d q = Vector9d::Zero();
  world.Distances(q, &d);
  for (size_t i = 0; i < world.pairs().size(); ++i) {
    const CollisionPair& pair = world.pairs()[i];
    if (pair.part != ChaserPart::kBody || pair.obstacle < 0) continue;
    double corner = 1e9;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d x(((c & 1) ? 0.5 : -0.5) * p.body_length, ((c & 2) ? 0.5 : -0.5) * p.body_width,
                              ((c & 4) ? 0.5 : -0.5) * p.body_height);
      corner = std::min(corner, test::PointObstacleDistance(scene, pair.obstacle, x));
    }
    const double sphere = test::PointObstacleDistance(scene, pair.obstacle, Eigen::Vector3d::Zero()) -
                          0.5 * Eigen::Vector3d(p.body_length, p.body_width, p.body_height).norm();
    INFO(pair.name);
    CHECK(d[i].distance <= corner + 2e-6);
    CHECK(d[i].distance >= sphere - 2e-6);
  }
}

TEST_CASE("CollisionWorld: a penetrating capsule has a negative signed distance (its depth)") {
  // Link 2 horizontal along +x at z = 0.25 (q2 = 0); a box whose top face is 0.05 m
  // below the axis over x in [1.6, 2.0]: the capsule (radius 0.1) is 0.05 m deep in it.
  Scene s = test::WallScene();
  s.obstacles[0].center = Eigen::Vector3d(1.8, 0.0, 0.25 - 0.05 - 0.5);
  s.obstacles[0].size = Eigen::Vector3d(0.4, 1.0, 1.0);
  const CollisionWorld world(s);
  Eigen::VectorXd d;
  world.Distances(Eigen::Vector3d(0.0, 0.0, 0.0), &d);
  int link2 = -1;
  for (size_t p = 0; p < world.pairs().size(); ++p) {
    if (world.pairs()[p].name == "link2/wall") link2 = static_cast<int>(p);
  }
  REQUIRE(link2 >= 0);
  CHECK(d[link2] == Approx(-0.05).margin(1e-3));  // EPA's accuracy
  CHECK(world.MinDistance(Eigen::Vector3d(0.0, 0.0, 0.0)) < 0.0);
}

TEST_CASE("CollisionWorld: analytic distance gradients match central differences of the distances") {
  const CollisionWorld world(RotatedScene());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int checked = 0;
  Eigen::VectorXd d, dp, dm;
  Eigen::MatrixXd g;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    world.DistanceGradients(q, &d, &g);
    Eigen::MatrixXd fd(d.size(), 3);
    const double h = 1e-3;  // FCL's distances carry ~1e-6 m of solver noise
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      world.Distances(qp, &dp);
      world.Distances(qm, &dm);
      fd.col(j) = (dp - dm) / (2 * h);
    }
    for (Eigen::Index p = 0; p < d.size(); ++p) {
      if (d[p] <= 0.01) continue;
      INFO(world.pairs()[p].name << " q2 = " << q.transpose() << " analytic " << g.row(p) << " fd " << fd.row(p));
      // Tolerance 3e-3 m/rad: the solver noise over 2h (1e-3 m/rad) plus the quotient's
      // truncation, O(h^2) times the curvature.
      CHECK((g.row(p) - fd.row(p)).norm() < 3e-3);
      ++checked;
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("CollisionWorld: SmallestDistances is the minimum over every pair (and over upper bounds), bit for bit") {
  // Brute force: every pair's distance (Distances, the same FCL calls), then the two minima.
  // The configurations sweep the whole joint space and move the body, so some of them
  // collide with the target and some fold link 2 into the body.
  for (const Scene& scene : {DefaultDockingScene(), RotatedScene(), test::WallScene()}) {
    const CollisionWorld world(scene);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-3.14159, 3.14159);
    int colliding = 0, skipped_some = 0;
    Eigen::VectorXd d;
    std::vector<PairDistance> nearest;
    for (int trial = 0; trial < 400; ++trial) {
      Vector9d q = Vector9d::Zero();
      for (int j = 0; j < 3; ++j) q[j] = 0.3 * u(rng);
      for (int j = 3; j < 6; ++j) q[j] = 0.1 * u(rng);
      for (int j = 6; j < 9; ++j) q[j] = u(rng);
      world.Distances(q, &d);
      double to_obstacles = INFINITY, smallest = INFINITY;
      int far = 0;
      for (size_t p = 0; p < world.pairs().size(); ++p) {
        if (world.pairs()[p].obstacle >= 0) to_obstacles = std::min(to_obstacles, d[static_cast<Eigen::Index>(p)]);
        smallest = std::min(smallest, d[static_cast<Eigen::Index>(p)]);
        if (d[static_cast<Eigen::Index>(p)] > to_obstacles + 1.0) ++far;
      }
      double a = INFINITY, b = INFINITY;
      world.SmallestDistances(q, &a, &b);
      CHECK(a == to_obstacles);
      CHECK(b == smallest);
      // With upper bounds (a running minimum): the minima with them, exactly, whether the
      // bound is above, between or below the pairs' minima.
      for (const double offset : {-0.3, -1e-9, 0.0, 0.05, 1.0}) {
        double bound_to = to_obstacles + offset, bound_smallest = std::min(bound_to, smallest + 0.5 * offset);
        const double expect_to = std::min(bound_to, to_obstacles), expect_smallest = std::min(bound_smallest, smallest);
        world.SmallestDistances(q, &bound_to, &bound_smallest);
        CHECK(bound_to == expect_to);
        CHECK(bound_smallest == expect_smallest);
      }
      // And against the distances with nearest points (another GJK output), to FCL's accuracy.
      world.Distances(q, &nearest);
      double with_points = INFINITY;
      for (const PairDistance& p : nearest) with_points = std::min(with_points, p.distance);
      CHECK(b == Approx(with_points).margin(2e-6));
      colliding += smallest <= 0.0;
      skipped_some += far > 0;
    }
    INFO("colliding " << colliding << ", with far pairs " << skipped_some);
    CHECK(colliding > 10);  // the penetrating branch is covered
    CHECK(skipped_some > 10);
  }
}

}  // namespace
}  // namespace safedock
