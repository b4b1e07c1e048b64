#pragma once
/// @file
/// SceneClearance: a scene's ConfigurationClearance, measured by FCL.

#include <memory>
#include <string>

#include "safedock/planning/collision_world.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock {

/// The chaser's clearance to `scene` from CollisionWorld's signed distances:
/// to_obstacles over the pairs with an obstacle, smallest over every pair (body/link 2
/// too). Thread-safe; allocates nothing per call after a thread's first.
class SceneClearance final : public ConfigurationClearance {
 public:
  /// Builds the scene's geometry (validated; throws std::invalid_argument).
  explicit SceneClearance(const Scene& scene);
  Clearance Measure(const Vector9d& q) const override;
  /// Exact as the default, but only the pairs that could go below `bound` are computed
  /// (CollisionWorld::SmallestDistances with the bound).
  Clearance MinWith(const Vector9d& q, const Clearance& bound) const override;
  /// The geometry and its pairs.
  const CollisionWorld& world() const { return world_; }

 private:
  CollisionWorld world_;
};

/// The clearance to the scene stored in the reference file `path` (its `scene:`
/// block), or null if the file holds no scene. Throws std::invalid_argument naming the
/// file for an unreadable file or a malformed scene.
std::shared_ptr<const SceneClearance> LoadReferenceClearance(const std::string& path);

}  // namespace safedock
