#pragma once
// Scenes for the planning tests.
#include "safedock/planning/scene.h"

namespace safedock::test {

// A wall (0.2 x 0.6 x 1.2 m box centred at (1.4, 0, 0) in N) in front of the chaser;
// the arm swings horizontally from psi1 = -1 to psi1 = +1 (theta1 = theta2 = 0), so
// the straight joint-space line sweeps the arm through the wall at psi1 = 0.
inline Scene WallScene() {
  Scene s;
  s.target_pose.setZero();
  SceneObstacle wall;
  wall.name = "wall";
  wall.center = Eigen::Vector3d(1.4, 0.0, 0.0);
  wall.size = Eigen::Vector3d(0.2, 0.6, 1.2);
  s.obstacles = {wall};
  s.start = Eigen::Vector3d(0.0, -1.0, 0.0);
  s.grasp_point = Eigen::Vector3d(3.0, 0.0, 0.0);
  return s;
}

inline Eigen::Vector3d WallGoal() { return Eigen::Vector3d(0.0, 1.0, 0.0); }

}  // namespace safedock::test
