// ArmPathPlanner (OMPL) and the closed-form IK: a wall between start and goal, checked
// densely with independent distances; every planner; seeds; IK against forward kinematics.
#include "safedock/planning/arm_path_planner.h"

#include <catch2/catch.hpp>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <random>
#include <thread>

#include "safedock/planning/arm_inverse_kinematics.h"
#include "safedock/planning/planning_error.h"
#include "tests/planning/independent_geometry.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

// The smallest independent lower bound on the checked pairs' distances along the
// polyline, every `step` rad.
double DensePathClearance(const Scene& scene, const std::vector<Eigen::Vector3d>& w, double step) {
  const SatelliteDynamics dyn(scene.chaser);
  double m = 1e9;
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((w[i + 1] - w[i]).norm() / step)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d q2 = w[i] + (w[i + 1] - w[i]) * (static_cast<double>(k) / n);
      m = std::min(m, test::CheckedPairsLowerBound(scene, dyn, scene.Configuration(q2), 200));
    }
  }
  return m;
}

TEST_CASE("ArmPathPlanner: with a wall between start and goal the straight line collides, the planned path does not") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  const Eigen::Vector3d goal = test::WallGoal();
  // Independent truth: the straight joint-space line hits the wall (sampled upper bound < 0).
  const SatelliteDynamics dyn(scene.chaser);
  const SatelliteKinematics mid = dyn.ForwardKinematics(scene.Configuration(0.5 * (scene.start + goal)));
  double upper = 0.0;
  test::CapsuleDistanceLowerBound(mid.link2_capsule.a, mid.link2_capsule.b, 0.1,
                                  [&](const Eigen::Vector3d& x) { return test::PointObstacleDistance(scene, 0, x); },
                                  200, &upper);
  CHECK(upper < 0.0);
  CHECK(DensePathClearance(scene, {scene.start, goal}, 0.01) < 0.0);

  PlannerOptions options;
  options.clearance_margin = 0.05;
  const ArmPathPlanner planner(world, options);
  const PlannedPath path = planner.Plan(scene.start, goal);
  REQUIRE(path.waypoints.size() >= 3);  // it must go around
  CHECK(path.waypoints.front() == scene.start);
  CHECK((path.waypoints.back() - goal).norm() < 1e-12);
  // Dense, independent: every 0.005 rad the lower bound on every checked distance is
  // positive; with the planner's margin 0.05 m and its own check every 0.01 rad (the
  // tip moves <= 0.025 m per 0.01 rad), it is even above 0.05 - 0.025 m.
  const double clearance = DensePathClearance(scene, path.waypoints, 0.005);
  INFO("dense independent clearance " << clearance << " m, planner's own min slack " << path.min_slack);
  CHECK(clearance > 0.025);
  CHECK(path.min_slack >= -1e-3);
  CHECK(path.length >= (goal - scene.start).norm());
}

TEST_CASE("ArmPathPlanner: RRT*, BIT* and PRM* are selectable and give collision-free paths") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  for (const char* name : {"rrtstar", "bitstar", "prmstar"}) {
    PlannerOptions options;
    options.planner = name;
    // An iteration budget, not a wall-clock one: a loaded machine or a sanitizer build
    // (several times slower) must not turn a found path into "no path in time". The
    // time limit is a ceiling only.
    options.max_iterations = 300;
    options.time_limit = 30.0;
    const ArmPathPlanner planner(world, options);
    const PlannedPath path = planner.Plan(scene.start, test::WallGoal());
    INFO(name);
    CHECK(path.planner == name);
    CHECK(DensePathClearance(scene, path.waypoints, 0.005) > 0.0);
  }
  PlannerOptions bad;
  bad.planner = "astar";
  CHECK_THROWS_WITH(ArmPathPlanner(world, bad), Catch::Contains("planner 'astar' is unknown"));
}

TEST_CASE("ArmPathPlanner: no path within the time limit is an error, not an empty path") {
  // A goal boxed in: the obstacle around the tip leaves its free pocket unreachable.
  Scene scene = test::WallScene();
  SceneObstacle cage;
  cage.name = "cage";
  cage.center = Eigen::Vector3d(-0.2, 1.8, 0.25);
  cage.size = Eigen::Vector3d(0.3, 0.3, 0.3);
  scene.obstacles = {cage};
  // Goal: a configuration whose whole arm is clear but that no motion reaches, since
  // joint limits psi1 in [-1.2, 1.2] and the wall plane below block every route.
  scene.joint_lower = Eigen::Vector3d(-0.05, -1.2, -0.05);
  scene.joint_upper = Eigen::Vector3d(0.05, 1.2, 0.05);
  SceneObstacle blade;
  blade.name = "blade";
  blade.center = Eigen::Vector3d(1.5, 0.0, 0.25);
  blade.size = Eigen::Vector3d(1.5, 0.05, 2.0);  // a thin plate in the x-z plane: psi1 = 0 is blocked
  scene.obstacles.push_back(blade);
  scene.start = Eigen::Vector3d(0.0, -1.0, 0.0);
  const CollisionWorld world(scene);
  PlannerOptions options;
  options.time_limit = 0.2;
  const ArmPathPlanner planner(world, options);
  try {
    planner.Plan(scene.start, Eigen::Vector3d(0.0, 1.0, 0.0));
    FAIL("no error");
  } catch (const PlanningError& e) {
    CHECK(e.kind() == PlanningError::Kind::kNoPath);
    CHECK_THAT(e.what(), Catch::Contains("no collision-free path") && Catch::Contains("within 0.2 s"));
  }
}

TEST_CASE("ArmPathPlanner: the same seed gives the same path in one process") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  PlannerOptions options;
  options.seed = 42;
  const ArmPathPlanner planner(world, options);
  const PlannedPath a = planner.Plan(scene.start, test::WallGoal());
  const PlannedPath b = planner.Plan(scene.start, test::WallGoal());
  REQUIRE(a.waypoints.size() == b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) CHECK(a.waypoints[i] == b.waypoints[i]);
}

// Plans the wall scene with `planner`, `seed` and an iteration budget.
PlannedPath PlanWall(const CollisionWorld& world, const std::string& planner, std::uint64_t seed, int iterations) {
  PlannerOptions options;
  options.planner = planner;
  options.seed = seed;
  options.max_iterations = iterations;
  options.time_limit = 60.0;  // a ceiling only: the budget ends the search
  return ArmPathPlanner(world, options).Plan(world.scene().start, test::WallGoal());
}

TEST_CASE("ArmPathPlanner: with an iteration budget each planner's path depends only on its seed") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  for (const char* name : {"rrtconnect", "rrtstar", "bitstar"}) {
    INFO(name);
    const int budget = std::string(name) == "rrtconnect" ? 100000 : 400;
    const PlannedPath a = PlanWall(world, name, 11, budget);
    CHECK_FALSE(a.stopped_by_time);
    CHECK(a.iterations > 0);
    // Other plans in between (another planner, another seed) leave nothing behind.
    PlanWall(world, "rrtstar", 99, 200);
    PlanWall(world, "rrtconnect", 5, 100000);
    const PlannedPath b = PlanWall(world, name, 11, budget);
    CHECK(b.iterations == a.iterations);
    REQUIRE(a.waypoints.size() == b.waypoints.size());
    for (size_t i = 0; i < a.waypoints.size(); ++i) CHECK(a.waypoints[i] == b.waypoints[i]);
    CHECK(a.length == b.length);
    // Another seed explores differently.
    const PlannedPath c = PlanWall(world, name, 12, budget);
    CHECK((c.waypoints.size() != a.waypoints.size() || c.length != a.length));
  }
  // PRM* (two threads and internal timers in OMPL) is not reproducible, but the budget bounds it.
  const PlannedPath prm = PlanWall(world, "prmstar", 11, 300);
  CHECK(DensePathClearance(scene, prm.waypoints, 0.005) > 0.0);
}

TEST_CASE("ArmPathPlanner: planning leaves OMPL's log level and process-wide seed as they were") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  const std::uint_fast32_t seed = ompl::RNG::getSeed();
  const ompl::msg::LogLevel before = ompl::msg::getLogLevel();
  for (const ompl::msg::LogLevel level : {ompl::msg::LOG_DEBUG, ompl::msg::LOG_NONE}) {
    ompl::msg::setLogLevel(level);
    for (const char* name : {"rrtconnect", "rrtstar", "bitstar", "prmstar"}) {
      INFO(name << " at log level " << level);
      try {
        PlanWall(world, name, 3, 100);
      } catch (const PlanningError&) {
        // A budget this small may find no path; the log level is what is checked.
      }
      CHECK(ompl::msg::getLogLevel() == level);
    }
  }
  // Also when the plan fails (one iteration finds no way around the wall).
  ompl::msg::setLogLevel(ompl::msg::LOG_INFO);
  CHECK_THROWS_WITH(PlanWall(world, "rrtconnect", 3, 1), Catch::Contains("within 1 iterations"));
  CHECK(ompl::msg::getLogLevel() == ompl::msg::LOG_INFO);
  ompl::msg::setLogLevel(before);
  CHECK(ompl::RNG::getSeed() == seed);
}

TEST_CASE("ArmPathPlanner: plans on two threads at once give the serial paths and restore the log level") {
  const Scene scene = test::WallScene();
  const CollisionWorld world(scene);
  const PlannedPath serial_a = PlanWall(world, "rrtstar", 21, 300);
  const PlannedPath serial_b = PlanWall(world, "bitstar", 22, 300);
  ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);
  PlannedPath a, b;
  std::thread first([&] { a = PlanWall(world, "rrtstar", 21, 300); });
  std::thread second([&] { b = PlanWall(world, "bitstar", 22, 300); });
  first.join();
  second.join();
  CHECK(ompl::msg::getLogLevel() == ompl::msg::LOG_DEBUG);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  CHECK(a.waypoints == serial_a.waypoints);
  CHECK(b.waypoints == serial_b.waypoints);
}

TEST_CASE("ArmPathPlanner: a negative iteration budget is refused") {
  const CollisionWorld world(test::WallScene());
  PlannerOptions options;
  options.max_iterations = -1;
  CHECK_THROWS_WITH(ArmPathPlanner(world, options), Catch::Contains("max_iterations = -1 must be >= 0"));
}

TEST_CASE("ArmInverseKinematics: every solution puts the tip on the target (forward kinematics, 1e-9 m)") {
  const SatelliteDynamics dyn;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    Vector9d q = Vector9d::Zero();
    for (int j = 3; j < 6; ++j) q[j] = 0.1 * u(rng);
    for (int j = 6; j < 9; ++j) q[j] = u(rng);
    const Eigen::Vector3d tip = dyn.TipPosition(q);
    const auto solutions = ArmInverseKinematics(dyn, q.head<6>(), tip);
    REQUIRE_FALSE(solutions.empty());
    bool found_original = false;
    for (const auto& s : solutions) {
      Vector9d qs = q;
      qs.tail<3>() = s;
      CHECK((dyn.TipPosition(qs) - tip).norm() < 1e-9);
      // The configuration we started from is among them (up to 2 pi).
      Eigen::Vector3d diff = s - q.tail<3>();
      for (int j = 0; j < 3; ++j) diff[j] = std::remainder(diff[j], 2.0 * 3.14159265358979323846);
      found_original = found_original || diff.norm() < 1e-6;
    }
    CHECK(found_original);
  }
  // Out of reach: farther than l1 + l2 = 2 m from the shoulder.
  Eigen::Matrix<double, 6, 1> body = Eigen::Matrix<double, 6, 1>::Zero();
  CHECK(ArmInverseKinematics(dyn, body, Eigen::Vector3d(0.4 + 2.01, 0.0, 0.25)).empty());
  CHECK_FALSE(ArmInverseKinematics(dyn, body, Eigen::Vector3d(0.4 + 1.99, 0.0, 0.25)).empty());
}

TEST_CASE("ArmPathPlanner: the grasp goal of the default scene is collision free and aligned with the approach") {
  const Scene scene = DefaultDockingScene();
  const CollisionWorld world(scene);
  const ArmPathPlanner planner(world);
  const Eigen::Vector3d goal = planner.GoalFromGrasp(scene.start);
  const SatelliteDynamics dyn(scene.chaser);
  CHECK((dyn.TipPosition(scene.Configuration(goal)) - scene.GoalTipInN()).norm() < 1e-9);
  CHECK(test::CheckedPairsLowerBound(scene, dyn, scene.Configuration(goal)) > 0.05 - 1e-3);
  const SatelliteKinematics k = dyn.ForwardKinematics(scene.Configuration(goal));
  CHECK(k.link2_rotation.col(0).dot(scene.ApproachInN()) > 0.0);
}

}  // namespace
}  // namespace safedock
