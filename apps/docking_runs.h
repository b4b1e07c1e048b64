#pragma once
/// @file
/// What `safedock simulate` and `safedock evaluate` share: guard options, episodes on
/// threads, the episode CSVs and summary.json.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "safedock/diagrams/docking/docking_episode.h"

namespace safedock::apps {

/// Applies `--funnel on|off` and `--filter NAME` (a SafetyLayerRegistry name; each
/// "" = keep the scenario's) to `scenario`. Throws std::invalid_argument for an
/// unknown value or a contradiction (--funnel off with a guarding filter). A new
/// filter takes its default settings.
void ApplyGuardOptions(const std::string& funnel, const std::string& filter, DockingScenario* scenario);

/// Runs `episodes` episodes of `docking` on `threads` threads, episode k with the
/// policy seed seed_of(k); writes DIR/episode_NNN.csv for each, prints a line per episode and
/// returns the results in episode order (their logs emptied: the CSVs hold them).
std::vector<DockingEpisodeResult> RunAndWriteEpisodes(const DockingDiagram& docking, int episodes,
                                                      const std::function<std::uint64_t(int)>& seed_of, int threads,
                                                      const std::string& dir);

/// summary.json for `results`: `header` (a JSON object's members, written as given),
/// one object per episode and the aggregate. Non-finite numbers are written as null.
/// Results that recorded a clearance (DockingEpisodeResult::has_clearance) also report
/// min_target_distance, min_clearance [m], min_clearance_time [s] and collided per
/// episode, and the aggregate the smallest distance to the target and the number of
/// episodes that collided.
std::string DockingSummaryJson(const std::string& header, const std::vector<DockingEpisodeResult>& results);

/// A JSON string literal for `s`.
std::string JsonString(const std::string& s);

}  // namespace safedock::apps
