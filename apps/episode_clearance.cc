#include "episode_clearance.h"

#ifdef SAFEDOCK_WITH_PLANNING
#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "safedock/planning/collision_world.h"
#include "safedock/planning/reference_planner.h"
#endif

namespace safedock::apps {

#ifndef SAFEDOCK_WITH_PLANNING
EpisodeClearanceCheck MakeClearanceCheck(const DockingScenario&) { return {}; }
#else
EpisodeClearanceCheck MakeClearanceCheck(const DockingScenario& scenario) {
  if (scenario.reference == "paper") return {};
  const std::optional<Scene> scene = LoadReferenceScene(scenario.reference);
  if (!scene) return {};
  auto world = std::make_shared<const CollisionWorld>(*scene);  // its queries are const and thread-safe
  return [world](const VectorLog& log) {
    EpisodeClearance c;
    c.min_target_distance = std::numeric_limits<double>::infinity();
    std::vector<PairDistance> d;
    for (int i = 0; i < log.num_samples(); ++i) {
      world->Distances(Vector9d(log.value(i).head<9>()), &d);
      for (size_t p = 0; p < d.size(); ++p) {
        if (world->pairs()[p].obstacle >= 0) c.min_target_distance = std::min(c.min_target_distance, d[p].distance);
        if (!c.collided && d[p].distance <= 0.0) {
          c.collided = true;
          c.collision_time = log.time(i);
        }
      }
    }
    return c;
  };
}
#endif

}  // namespace safedock::apps
