#pragma once
/// @file
/// The figures of a planned reference (`safedock plan`), drawn with gnuplot.

#include <string>

#include "safedock/planning/collision_world.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/planning/tube_certificate.h"

namespace safedock {

/// Writes STEM_joints.png, STEM_clearance.png and STEM_tube.png from `csv` (the plan's
/// ReferencePlanCsv, written before), and STEM_workspace.png: the tip's path in N, top
/// and side view, with the tube envelope (the certificate's `bound` on link 2's
/// displacement every 0.5 s) and the obstacles' edges. Each figure appears whole or
/// not at all (drawn to a temporary PNG, then renamed); the workspace figure's data
/// files are removed afterwards. Throws std::runtime_error if gnuplot fails.
void WriteReferencePlanFigures(const ReferencePlan& plan, const CollisionWorld& world, TubeBound bound,
                               const std::string& csv, const std::string& stem);

}  // namespace safedock
