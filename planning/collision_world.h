#pragma once
/// @file
/// CollisionWorld: signed distances between the chaser's bodies and the scene (FCL).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/planning/scene.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// The chaser's collision bodies: the body box and the two link capsules.
enum class ChaserPart {
  kBody,   ///< the body box
  kLink1,  ///< link 1's capsule (shoulder to elbow)
  kLink2   ///< link 2's capsule (elbow to tip)
};

/// One pair whose distance is checked. The pair list follows the shared model
/// specification: body-link 1 (adjacent at the shoulder) is not checked; body-link 2
/// is; every chaser part is checked against every obstacle. Link 1-link 2 are
/// adjacent at the elbow as well (their capsules always overlap there, and the seed's
/// own reference folds link 2 onto link 1), so that pair is not checked either.
struct CollisionPair {
  /// The chaser part of the pair.
  ChaserPart part = ChaserPart::kBody;
  /// Index of the obstacle in Scene::obstacles, or -1 for the chaser body (pair body-link 2).
  int obstacle = -1;
  /// "link2/target_body", "body/link2", ...
  std::string name;
};

/// Signed distance of one pair and its nearest points.
struct PairDistance {
  /// Signed distance [m]: > 0 apart (FCL's GJK distance), <= 0 overlapping. An
  /// overlapping capsule's value is min over its axis of the other solid's signed
  /// distance function minus the radius (the depth of its deepest point; exact for
  /// a sphere-like overlap, not the minimal separating translation); body-obstacle
  /// overlaps use FCL's contact penetration depth.
  double distance = 0.0;
  /// Nearest point on the chaser part, in N [m] (for an overlapping pair: the deepest point).
  Eigen::Vector3d point_on_part = Eigen::Vector3d::Zero();
  /// Nearest point on the other body, in N [m].
  Eigen::Vector3d point_on_other = Eigen::Vector3d::Zero();
};

/// The scene's collision geometry in FCL: links as capsules of radius
/// `link_radius` around their axes, the chaser body as its box, obstacles as
/// boxes and cylinders. FCL stays inside the .cc (pimpl). Immutable after
/// construction; every query is const and thread-safe.
class CollisionWorld {
 public:
  /// Builds the geometry of `scene` (validated first; throws std::invalid_argument).
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// The scene this world was built from.
  const Scene& scene() const;
  /// The checked pairs, in the order of every distance vector.
  const std::vector<CollisionPair>& pairs() const;

  /// Signed distances and nearest points of every pair at the full configuration
  /// q (9, as SatelliteDynamics); `out` is resized to pairs().size().
  void Distances(const Vector9d& q, std::vector<PairDistance>* out) const;
  /// At the full configuration q (9): the smallest distance over the pairs with an
  /// obstacle (`to_obstacles`) and over every pair (`smallest`) [m], the minima of
  /// Distances(q), computing only the pairs that bounding spheres cannot rule out
  /// (near a target: one to three of them instead of all). Both enter as upper bounds
  /// and leave as the minima of those and the pairs' distances, exactly: +inf asks for
  /// the minima themselves, a running minimum lets every pair that cannot go below it be
  /// skipped. Requires *smallest <= *to_obstacles on entry.
  void SmallestDistances(const Vector9d& q, double* to_obstacles, double* smallest) const;
  /// The distances only (no nearest points) at the full configuration q (9); `out` is
  /// resized to pairs().size() [m].
  void Distances(const Vector9d& q, Eigen::VectorXd* out) const;
  /// The distances only (no nearest points), at joint angles q2 with the body at
  /// the scene's body pose; `out` is resized to pairs().size() [m].
  void Distances(const Eigen::Vector3d& q2, Eigen::VectorXd* out) const;
  /// The distances at joint angles q2 (as Distances) and their gradients with
  /// respect to q2, one row per pair [m/rad]: analytic, from FCL's nearest points
  /// (d distance = n . (dp_other - dp_part), n the unit vector from the part's to the
  /// other's nearest point, dp the motion of the nearest point's axis point). Valid
  /// where the distance is positive and the nearest features are unique (a
  /// penetrating pair gets a zero row).
  void DistanceGradients(const Eigen::Vector3d& q2, Eigen::VectorXd* distances, Eigen::MatrixXd* gradients) const;
  /// The smallest signed distance over all pairs at joint angles q2 [m]; `pair`
  /// (if not null) receives its index.
  double MinDistance(const Eigen::Vector3d& q2, int* pair = nullptr) const;
  /// min over pairs p of (distance_p - margins[p]) at joint angles q2 [m], i.e.
  /// the smallest clearance beyond each pair's required margin; `pair` receives
  /// the minimiser. Throws std::invalid_argument if margins has the wrong size.
  double MinSlack(const Eigen::Vector3d& q2, const Eigen::VectorXd& margins, int* pair = nullptr) const;

  /// Forward kinematics of the chaser (the model the distances use).
  const SatelliteDynamics& dynamics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace safedock
