#pragma once
// Independent distance computations for the planning tests: closed-form point
// distances and densely sampled segments, sharing nothing with FCL or with
// safedock's CollisionWorld. Units: m, frames: N.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "safedock/planning/scene.h"
#include "safedock/systems/satellite/rotations.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock::test {

// Signed distance from x to a box (centre c, rotation r, full edge lengths size):
// > 0 outside (Euclidean), < 0 inside (minus the depth to the nearest face).
inline double PointBoxDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& c, const Eigen::Matrix3d& r,
                               const Eigen::Vector3d& size) {
  const Eigen::Vector3d local = r.transpose() * (x - c);
  const Eigen::Vector3d q = local.cwiseAbs() - 0.5 * size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

// Signed distance from x to a solid cylinder (centre c, axis = r's z column, radius, length).
inline double PointCylinderDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& c, const Eigen::Matrix3d& r,
                                    double radius, double length) {
  const Eigen::Vector3d local = r.transpose() * (x - c);
  const double radial = std::hypot(local.x(), local.y()) - radius;
  const double axial = std::abs(local.z()) - 0.5 * length;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return outside + std::min(std::max(radial, axial), 0.0);
}

// Signed distance of x to obstacle i of the scene.
inline double PointObstacleDistance(const Scene& scene, int i, const Eigen::Vector3d& x) {
  Eigen::Vector3d c;
  Eigen::Matrix3d r;
  scene.ObstaclePose(i, &c, &r);
  const SceneObstacle& o = scene.obstacles[static_cast<size_t>(i)];
  return o.shape == SceneObstacle::Shape::kBox ? PointBoxDistance(x, c, r, o.size)
                                               : PointCylinderDistance(x, c, r, o.radius, o.length);
}

// A lower bound on the distance between a capsule (segment a-b, radius) and a solid
// whose signed point distance is `f` (1-Lipschitz): the minimum over n + 1 evenly
// spaced axis points, minus half the spacing, minus the radius. Also returns the
// sampled minimum (an upper bound on the true distance) in `upper` if not null.
template <typename F>
double CapsuleDistanceLowerBound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, F&& f, int n,
                                 double* upper = nullptr) {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) m = std::min(m, f(a + (b - a) * (static_cast<double>(i) / n)));
  if (upper) *upper = m - radius;
  return m - 0.5 * (b - a).norm() / n - radius;
}

// A lower bound on the smallest distance of the spec's checked pairs at q:
// link 1 and link 2 against every obstacle, link 2 against the chaser body box, and
// the chaser body (through its bounding sphere) against every obstacle.
inline double CheckedPairsLowerBound(const Scene& scene, const SatelliteDynamics& dynamics, const Vector9d& q,
                                     int samples = 400) {
  const SatelliteKinematics k = dynamics.ForwardKinematics(q);
  const SatelliteParameters& p = scene.chaser;
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(scene.obstacles.size()); ++i) {
    const auto f = [&](const Eigen::Vector3d& x) { return PointObstacleDistance(scene, i, x); };
    m = std::min(m, CapsuleDistanceLowerBound(k.link1_capsule.a, k.link1_capsule.b, p.link_radius, f, samples));
    m = std::min(m, CapsuleDistanceLowerBound(k.link2_capsule.a, k.link2_capsule.b, p.link_radius, f, samples));
    const double half_diagonal =
        0.5 * Eigen::Vector3d(p.body_length, p.body_width, p.body_height).norm();
    m = std::min(m, f(k.body_position) - half_diagonal);
  }
  const Eigen::Vector3d size(p.body_length, p.body_width, p.body_height);
  const auto body = [&](const Eigen::Vector3d& x) { return PointBoxDistance(x, k.body_position, k.body_rotation, size); };
  m = std::min(m, CapsuleDistanceLowerBound(k.link2_capsule.a, k.link2_capsule.b, p.link_radius, body, samples));
  return m;
}

}  // namespace safedock::test
