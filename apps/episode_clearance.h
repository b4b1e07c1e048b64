#pragma once
/// @file
/// The clearance of simulated episodes to the scene a planned reference was planned in.

#include "docking_runs.h"

namespace safedock::apps {

/// The check for `scenario`'s planned reference: the scene stored in its reference
/// file (`scene:` block), FCL signed distances (planning/collision_world.h) at every
/// logged sample (the scenario's log_period; between samples nothing is checked).
/// Empty (no check) for the paper reference, a reference file without a scene, or a
/// build without planning.
EpisodeClearanceCheck MakeClearanceCheck(const DockingScenario& scenario);

}  // namespace safedock::apps
