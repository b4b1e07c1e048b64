#include "episode_clearance.h"

#ifdef SAFEDOCK_WITH_PLANNING
#include "safedock/planning/scene_clearance.h"
#endif

namespace safedock::apps {

std::shared_ptr<const ConfigurationClearance> MakeScenarioClearance(const DockingScenario& scenario) {
#ifdef SAFEDOCK_WITH_PLANNING
  if (scenario.reference != "paper") return LoadReferenceClearance(scenario.reference);
#else
  (void)scenario;
#endif
  return nullptr;
}

}  // namespace safedock::apps
