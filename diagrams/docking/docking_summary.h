#pragma once
/// @file
/// DockingSummaryJson: summary.json of a set of docking episodes (`safedock simulate`,
/// `evaluate`, `simulate --replay`).

#include <string>
#include <vector>

#include "safedock/diagrams/docking/docking_episode.h"

namespace safedock {

/// summary.json for `results`: the members of `header_json` (the text of a JSON object,
/// e.g. the command's settings), then one object per episode ("episodes") and the
/// aggregate ("aggregate"), indented by 2. Non-finite numbers are written as null.
/// Results that recorded a clearance (DockingEpisodeResult::has_clearance) also report
/// min_target_distance, min_clearance [m], min_clearance_time [s] and collided per
/// episode, and the aggregate the smallest distance to the target and the number of
/// episodes that collided. Throws std::invalid_argument if `header_json` is not a JSON object.
std::string DockingSummaryJson(const std::string& header_json, const std::vector<DockingEpisodeResult>& results);

}  // namespace safedock
