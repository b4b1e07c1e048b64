#include "safedock/planning/scene_clearance.h"

#include <algorithm>
#include <limits>

#include "safedock/planning/reference_planner.h"

namespace safedock {

SceneClearance::SceneClearance(const Scene& scene) : world_(scene) {}

Clearance SceneClearance::Measure(const Vector9d& q) const {
  return MinWith(q, Clearance{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
}

Clearance SceneClearance::MinWith(const Vector9d& q, const Clearance& bound) const {
  Clearance c = bound;
  world_.SmallestDistances(q, &c.to_obstacles, &c.smallest);
  return c;
}

std::shared_ptr<const SceneClearance> LoadReferenceClearance(const std::string& path) {
  const std::optional<Scene> scene = LoadReferenceScene(path);
  if (!scene) return nullptr;
  return std::make_shared<const SceneClearance>(*scene);
}

}  // namespace safedock
