#pragma once
/// @file
/// Scene: the chaser, the target satellite's collision geometry and the grasp, for planning.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/systems/satellite/satellite_parameters.h"

namespace safedock {

/// One rigid part of the target: a box or a cylinder, posed in the target frame T.
struct SceneObstacle {
  /// Shape of the part.
  enum class Shape {
    kBox,      ///< a box with edge lengths `size`
    kCylinder  ///< a solid cylinder with `radius` and `length` along its own z axis
  };
  /// Unique name, used in messages and reports (e.g. "left_panel").
  std::string name;
  /// Box or cylinder.
  Shape shape = Shape::kBox;
  /// Centre of the part in T [m].
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// Z-Y-X Euler angles (roll, pitch, yaw) [rad] of the part's frame in T:
  /// R = Rz(yaw) Ry(pitch) Rx(roll), the convention of the chaser body.
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  /// kBox: edge lengths along the part's own x, y, z axes [m].
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  /// kCylinder: radius [m]; the axis is the part's own z axis.
  double radius = 0.1;
  /// kCylinder: length along the axis [m], centred on `center`.
  double length = 1.0;
};

/// What the planner plans in: the chaser (satellite with its two-link arm, body
/// held at `body_pose`), the target satellite's parts at `target_pose` in N, and
/// the grasp. Frames: N inertial, B chaser body, T target. Plain value.
struct Scene {
  /// The chaser's geometry and masses (SatelliteParameters defaults; not read from YAML).
  SatelliteParameters chaser;
  /// The chaser body's reference q1 = (x, y, z [m], phi, theta, psi [rad]), held
  /// fixed while the arm moves.
  Eigen::Matrix<double, 6, 1> body_pose = Eigen::Matrix<double, 6, 1>::Zero();
  /// Start joint angles (theta1, psi1, theta2) [rad].
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  /// The largest |joint limit| [rad]: two whole turns either way. Wider limits mean
  /// nothing for the arm's revolute joints, and the planner's motion checks, stepped
  /// through the space's extent, would then outlast any time limit.
  static constexpr double kMaxJointLimit = 4.0 * 3.14159265358979323846;
  /// Lower joint limits of the planning space [rad], >= -kMaxJointLimit.
  Eigen::Vector3d joint_lower = Eigen::Vector3d::Constant(-3.14159265358979323846);
  /// Upper joint limits of the planning space [rad], <= kMaxJointLimit.
  Eigen::Vector3d joint_upper = Eigen::Vector3d::Constant(3.14159265358979323846);
  /// Target frame T in N: origin (x, y, z) [m] and Z-Y-X Euler angles (roll, pitch, yaw) [rad].
  Eigen::Matrix<double, 6, 1> target_pose = Eigen::Matrix<double, 6, 1>::Zero();
  /// The target's parts (obstacles), posed in T.
  std::vector<SceneObstacle> obstacles;
  /// Grasp point on the target, in T [m].
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();
  /// Approach direction in T (the direction the gripper moves in onto the grasp
  /// point; need not be normalised, must not be zero).
  Eigen::Vector3d approach = Eigen::Vector3d::UnitY();
  /// Distance [m] from the grasp point back along the approach direction to the
  /// tip at the goal (the pre-grasp pose the planned reference ends in).
  double standoff = 0.35;

  /// Rotation of T in N.
  Eigen::Matrix3d TargetRotation() const;
  /// Pose of obstacle `i` in N: its centre [m] and rotation (part frame to N).
  void ObstaclePose(int i, Eigen::Vector3d* center, Eigen::Matrix3d* rotation) const;
  /// Grasp point in N [m].
  Eigen::Vector3d GraspPointInN() const;
  /// Unit approach direction in N.
  Eigen::Vector3d ApproachInN() const;
  /// The goal tip position in N [m]: GraspPointInN() - standoff ApproachInN().
  Eigen::Vector3d GoalTipInN() const;
  /// The full 9-vector q for joint angles q2 with the body at body_pose.
  Eigen::Matrix<double, 9, 1> Configuration(const Eigen::Vector3d& q2) const;

  /// Throws std::invalid_argument naming the field and value for a non-positive
  /// size, radius, length or standoff, a zero approach direction, non-finite
  /// values, duplicate or empty obstacle names, joint limits with lower >= upper,
  /// or a start outside the limits.
  void Validate() const;
};

/// The built-in docking scene: the chaser at the origin with its arm stretched
/// along +x of B (q2 = 0); the target's box body (0.8 m cube) centred at
/// (1.2, 1.9, 0.75) m in N, two solar-panel wings (1.4 x 0.7 x 0.04 m plates
/// on either side along T's x axis) and a boom antenna (cylinder, radius 0.05 m,
/// length 0.6 m) sticking out of the face that looks at the chaser (T's -y face),
/// across the arm's direct joint-space motion; the grasp point is the centre of
/// that face, approached along +y with a 0.35 m standoff.
Scene DefaultDockingScene();

/// Reads a scene from YAML text (format in docs/planning.md); keys left out keep
/// the defaults of DefaultDockingScene() except `target.parts`, which replaces
/// the default parts when given. Throws std::invalid_argument "source:line: ..."
/// naming the key and value for syntax errors, unknown keys, keys given twice (in any
/// map), wrong types and values that Scene::Validate() rejects.
Scene ParseScene(const std::string& yaml, const std::string& source = "<scene>");
/// Reads a scene file (as ParseScene); an unreadable file throws std::invalid_argument.
Scene LoadScene(const std::string& path);
/// The scene as YAML that ParseScene reads back to the same values.
std::string SceneToYaml(const Scene& scene);

}  // namespace safedock
