// Scenes: the built-in docking scene, YAML round trip, and bad scenes with clear errors.
#include "safedock/planning/scene.h"

#include <catch2/catch.hpp>

#include "safedock/planning/arm_path_planner.h"
#include "safedock/planning/collision_world.h"
#include "safedock/planning/planning_error.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

TEST_CASE("Scene: the built-in docking scene is valid and its pre-grasp point is where the docs say") {
  const Scene s = DefaultDockingScene();
  REQUIRE_NOTHROW(s.Validate());
  REQUIRE(s.obstacles.size() == 4);
  CHECK(s.obstacles[3].shape == SceneObstacle::Shape::kCylinder);
  // Grasp: centre of T's -y face, (1.2, 1.9 - 0.4, 0.75); tip 0.35 m before it along +y.
  CHECK((s.GraspPointInN() - Eigen::Vector3d(1.2, 1.5, 0.75)).norm() < 1e-15);
  CHECK((s.GoalTipInN() - Eigen::Vector3d(1.2, 1.15, 0.75)).norm() < 1e-15);
}

TEST_CASE("Scene: YAML round trip keeps every value") {
  Scene s = DefaultDockingScene();
  s.target_pose << 0.1, 2.0, 0.3, 0.1, -0.2, 0.3;
  s.obstacles[1].rpy = Eigen::Vector3d(0.01, 0.02, 0.03);
  s.start = Eigen::Vector3d(0.1, 0.2, -0.3);
  s.standoff = 0.4;
  const Scene b = ParseScene(SceneToYaml(s));
  CHECK(b.target_pose == s.target_pose);
  CHECK(b.start == s.start);
  CHECK(b.standoff == s.standoff);
  REQUIRE(b.obstacles.size() == s.obstacles.size());
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    CHECK(b.obstacles[i].name == s.obstacles[i].name);
    CHECK(b.obstacles[i].shape == s.obstacles[i].shape);
    CHECK(b.obstacles[i].center == s.obstacles[i].center);
    CHECK(b.obstacles[i].rpy == s.obstacles[i].rpy);
    CHECK(b.obstacles[i].size == s.obstacles[i].size);
    CHECK(b.obstacles[i].radius == s.obstacles[i].radius);
    CHECK(b.obstacles[i].length == s.obstacles[i].length);
  }
  CHECK(b.grasp_point == s.grasp_point);
  CHECK(b.approach == s.approach);
}

TEST_CASE("Scene: malformed YAML is refused with the file, line, key and value") {
  CHECK_THROWS_WITH(ParseScene("target: {pose: [1, 2\n", "s.yaml"),
                    Catch::Contains("s.yaml:") && Catch::Contains("YAML syntax error"));
  CHECK_THROWS_WITH(ParseScene("grasp:\n  standof: 0.3\n", "s.yaml"),
                    Catch::Contains("s.yaml:2: unknown key 'grasp.standof'"));
  CHECK_THROWS_WITH(ParseScene("grasp:\n  standoff: far\n", "s.yaml"),
                    Catch::Contains("s.yaml:2: grasp.standoff = 'far' is not a number"));
  CHECK_THROWS_WITH(ParseScene("chaser:\n  start: [0, 1]\n", "s.yaml"),
                    Catch::Contains("s.yaml:2: chaser.start has 2 entries, expected 3"));
  CHECK_THROWS_WITH(ParseScene("target:\n  parts:\n    - {name: a, box: [1, -1, 1]}\n", "s.yaml"),
                    Catch::Contains("s.yaml:3: target.parts[0].box[1] = -1 must be > 0"));
  CHECK_THROWS_WITH(ParseScene("target:\n  parts:\n    - {name: a}\n", "s.yaml"),
                    Catch::Contains("s.yaml:3: target.parts[0] has no shape"));
  CHECK_THROWS_WITH(ParseScene("target:\n  parts:\n    - {name: a, box: [1, 1, 1]}\n    - {name: a, box: [1, 1, 1]}\n",
                               "s.yaml"),
                    Catch::Contains("s.yaml:4: target.parts[1].name = 'a' is used twice"));
  CHECK_THROWS_WITH(ParseScene("grasp: {approach: [0, 0, 0]}\n", "s.yaml"),
                    Catch::Contains("s.yaml:1: grasp.approach is the zero vector"));
  CHECK_THROWS_WITH(ParseScene("chaser: {start: [4, 0, 0]}\n", "s.yaml"),
                    Catch::Contains("s.yaml:1: chaser.start[0] = 4 is outside the joint limits"));
  CHECK_THROWS_WITH(LoadScene("/nonexistent/scene.yaml"), Catch::Contains("cannot be read"));
  // Checks across keys name the line of the first key they are about.
  CHECK_THROWS_WITH(ParseScene("grasp: {standoff: 0.3}\nchaser:\n  joint_lower: [1, -1, -1]\n  joint_upper: [0, 1, 1]\n",
                               "s.yaml"),
                    "s.yaml:3: chaser.joint_lower[0] = 1 is not below chaser.joint_upper[0] = 0");
  // A programmatic scene has no lines.
  Scene s = DefaultDockingScene();
  s.standoff = -1.0;
  CHECK_THROWS_WITH(s.Validate(), "grasp.standoff = -1 must be > 0 and finite");
}

TEST_CASE("Scene: a key given twice is refused, not silently resolved to one of them") {
  // The known bug: the second standoff was ignored (yaml-cpp finds the first).
  CHECK_THROWS_WITH(ParseScene("grasp:\n  standoff: 0.35\n  standoff: -5\n", "s.yaml"),
                    "s.yaml:3: duplicate key 'grasp.standoff' (first given at line 2)");
  CHECK_THROWS_WITH(ParseScene("grasp: {standoff: 0.3}\ntarget: {pose: [0, 0, 0, 0, 0, 0]}\ngrasp: {standoff: 0.4}\n",
                               "s.yaml"),
                    "s.yaml:3: duplicate key 'grasp' (first given at line 1)");
  CHECK_THROWS_WITH(ParseScene("target:\n  parts:\n    - {name: a, box: [1, 1, 1], box: [2, 2, 2]}\n", "s.yaml"),
                    "s.yaml:3: duplicate key 'target.parts[0].box' (first given at line 3)");
  CHECK_THROWS_WITH(
      ParseScene("target:\n  parts:\n    - name: c\n      cylinder: {radius: 0.1, length: 1, radius: 0.2}\n", "s.yaml"),
      "s.yaml:4: duplicate key 'target.parts[0].cylinder.radius' (first given at line 4)");
}

TEST_CASE("Scene: a start overlapping an obstacle is a clear error naming the pair") {
  Scene s = test::WallScene();
  s.start = Eigen::Vector3d(0.0, 0.0, 0.0);  // the stretched arm pierces the wall
  const CollisionWorld world(s);
  const ArmPathPlanner planner(world);
  try {
    planner.Plan(s.start, test::WallGoal());
    FAIL("no error");
  } catch (const PlanningError& e) {
    CHECK(e.kind() == PlanningError::Kind::kStartInCollision);
    CHECK_THAT(e.what(), Catch::Contains("start configuration") && Catch::Contains("in collision") &&
                             Catch::Contains("link1/wall at signed distance -0.2 m"));  // axis 0.1 m deep + radius
  }
  // A goal in collision likewise.
  try {
    planner.Plan(test::WallGoal(), Eigen::Vector3d(0.0, 0.0, 0.0));
    FAIL("no error");
  } catch (const PlanningError& e) {
    CHECK(e.kind() == PlanningError::Kind::kGoalInCollision);
    CHECK_THAT(e.what(), Catch::Contains("goal configuration"));
  }
}

TEST_CASE("Scene: an unreachable grasp is reported with the distance and the arm's reach") {
  Scene s = DefaultDockingScene();
  s.target_pose.head<3>() = Eigen::Vector3d(5.0, 0.0, 0.0);
  const CollisionWorld world(s);
  const ArmPathPlanner planner(world);
  try {
    planner.GoalFromGrasp(s.start);
    FAIL("no error");
  } catch (const PlanningError& e) {
    CHECK(e.kind() == PlanningError::Kind::kGoalUnreachable);
    CHECK_THAT(e.what(), Catch::Contains("unreachable") && Catch::Contains("the arm reaches from 0 to 2 m"));
  }
}

}  // namespace
}  // namespace safedock
