#pragma once
/// @file
/// Planning joined to the docking application: the clearance a docking loop on a
/// planned reference records, and the scenario written beside a planned reference.
/// (Above planning/ and diagrams/docking/, which know nothing of each other.)

#include <memory>
#include <string>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock {

/// The distance function of `scenario`'s planned reference: the scene stored in its
/// reference file (`scene:` block), measured by SceneClearance (FCL). Null (nothing to
/// check) for the paper's reference or a reference file without a scene. Loops and
/// training runs given it record the clearance at every accepted integrator step
/// (DockingLoopOptions::clearance). Throws std::invalid_argument naming the file for
/// an unreadable reference file or a malformed scene.
std::shared_ptr<const ConfigurationClearance> ScenarioClearance(const DockingScenario& scenario);

/// The docking scenario beside a planned reference, as YAML: the paper's keys, with the
/// planned reference (as `reference_path` names it), the certified funnel, the certified
/// horizon and the reference's start as the initial state; a comment line gives the
/// certificate's summary.
std::string PlannedScenarioYaml(const ReferencePlan& plan, const std::string& reference_path);

}  // namespace safedock
