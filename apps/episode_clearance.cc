#include "episode_clearance.h"

#ifdef SAFEDOCK_WITH_PLANNING
#include "safedock/planning/docking/docking_planning.h"
#endif

namespace safedock::apps {

std::shared_ptr<const ConfigurationClearance> MakeScenarioClearance(const DockingScenario& scenario) {
#ifdef SAFEDOCK_WITH_PLANNING
  return ScenarioClearance(scenario);
#else
  (void)scenario;
  return nullptr;
#endif
}

}  // namespace safedock::apps
