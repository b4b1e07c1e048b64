#pragma once
/// @file
/// The clearance to the scene a planned reference was planned in.

#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock::apps {

/// ScenarioClearance (planning/docking/docking_planning.h) of `scenario`; null in a
/// build without planning.
std::shared_ptr<const ConfigurationClearance> MakeScenarioClearance(const DockingScenario& scenario);

}  // namespace safedock::apps
