#pragma once
// ScenarioClearance: the clearance to a planned scenario's scene, for the Python loops.

#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/satellite/configuration_clearance.h"
#ifdef SAFEDOCK_PYTHON_PLANNING
#include "safedock/planning/scene_clearance.h"
#endif

namespace safedock::python {

// The scene stored in the scenario's reference file, measured by planning's
// SceneClearance (as the command line's loops do); null for the paper reference, a
// reference file without a scene, or a module built without planning.
inline std::shared_ptr<const ConfigurationClearance> ScenarioClearance(const DockingScenario& scenario) {
#ifdef SAFEDOCK_PYTHON_PLANNING
  if (scenario.reference != "paper") return LoadReferenceClearance(scenario.reference);
#endif
  (void)scenario;
  return nullptr;
}

}  // namespace safedock::python
