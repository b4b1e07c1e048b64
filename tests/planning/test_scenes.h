#pragma once
// Scenes for the planning tests.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "safedock/common/trajectories/quintic_spline.h"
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

// The arm held stretched along +x (q2 = 0) and a 0.2 m cube whose bottom face is `c`
// above link 2's capsule: link2/box is the binding pair, at distance c.
struct StaticCase {
  Scene scene;
  std::shared_ptr<QuinticSpline> reference;
  explicit StaticCase(double c) {
    SceneObstacle box;
    box.name = "box";
    box.size = Eigen::Vector3d(0.2, 0.2, 0.2);
    box.center = Eigen::Vector3d(1.9, 0.0, 0.25 + 0.1 + c + 0.1);
    scene.obstacles = {box};
    const Eigen::MatrixXd z = Eigen::MatrixXd::Zero(2, 9);
    reference = std::make_shared<QuinticSpline>(std::vector<double>{0.0, 10.0}, z, z, z);
  }
};

}  // namespace safedock::test
