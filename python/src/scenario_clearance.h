#pragma once
// ClearanceOf: the clearance to a planned scenario's scene, for the Python loops.

#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/satellite/configuration_clearance.h"
#ifdef SAFEDOCK_PYTHON_PLANNING
#include "safedock/planning/docking/docking_planning.h"
#endif

namespace safedock::python {

// planning/docking's ScenarioClearance (the one the command line's loops use); null in
// a module built without planning.
inline std::shared_ptr<const ConfigurationClearance> ClearanceOf(const DockingScenario& scenario) {
#ifdef SAFEDOCK_PYTHON_PLANNING
  return safedock::ScenarioClearance(scenario);
#endif
  (void)scenario;
  return nullptr;
}

}  // namespace safedock::python
