#include "safedock/planning/scene_clearance.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "safedock/planning/reference_planner.h"

namespace safedock {

SceneClearance::SceneClearance(const Scene& scene) : world_(scene) {}

Clearance SceneClearance::Measure(const Vector9d& q) const {
  thread_local std::vector<PairDistance> distances;
  world_.Distances(q, &distances);
  Clearance c{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const std::vector<CollisionPair>& pairs = world_.pairs();
  for (std::size_t p = 0; p < distances.size(); ++p) {
    if (pairs[p].obstacle >= 0) c.to_obstacles = std::min(c.to_obstacles, distances[p].distance);
    c.smallest = std::min(c.smallest, distances[p].distance);
  }
  return c;
}

std::shared_ptr<const SceneClearance> LoadReferenceClearance(const std::string& path) {
  const std::optional<Scene> scene = LoadReferenceScene(path);
  if (!scene) return nullptr;
  return std::make_shared<const SceneClearance>(*scene);
}

}  // namespace safedock
