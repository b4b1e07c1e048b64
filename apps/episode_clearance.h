#pragma once
/// @file
/// The clearance to the scene a planned reference was planned in.

#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock::apps {

/// The distance function of `scenario`'s planned reference: the scene stored in its
/// reference file (`scene:` block), measured by planning's SceneClearance (FCL). Null
/// (nothing to check) for the paper reference, a reference file without a scene, or a
/// build without planning. Loops and training runs given it record the clearance at
/// every accepted integrator step (DockingLoopOptions::clearance).
std::shared_ptr<const ConfigurationClearance> MakeScenarioClearance(const DockingScenario& scenario);

}  // namespace safedock::apps
