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

/// Applies `--funnel on|off` and `--filter dwell_time_funnel|funnel|cbf|none` (each
/// "" = keep the scenario's) to `scenario`. Throws std::invalid_argument for an
/// unknown value or a contradiction (--funnel off with a filter other than none).
void ApplyGuardOptions(const std::string& funnel, const std::string& filter, DockingScenario* scenario);

/// An episode's clearance to the planned scene, judged at the logged samples.
struct EpisodeClearance {
  /// Smallest signed distance between a chaser part and a target part [m].
  double min_target_distance = 0.0;
  /// Whether any checked pair (the target's parts, and body/link 2) had distance <= 0.
  bool collided = false;
  /// Time of the first such sample [s] (if collided).
  double collision_time = 0.0;
};

/// Judges an episode's logged trajectory (state first in each sample) against a scene.
using EpisodeClearanceCheck = std::function<EpisodeClearance(const VectorLog& log)>;

/// Runs `episodes` episodes of `docking` on `threads` threads, episode k with the
/// policy seed seed_of(k); writes DIR/episode_NNN.csv for each, prints a line per episode and
/// returns the results in episode order (their logs emptied: the CSVs hold them). With
/// `check`, each episode's log is judged too and the verdicts are stored in `clearances`.
std::vector<DockingEpisodeResult> RunAndWriteEpisodes(const DockingDiagram& docking, int episodes,
                                                      const std::function<std::uint64_t(int)>& seed_of, int threads,
                                                      const std::string& dir, const EpisodeClearanceCheck& check = {},
                                                      std::vector<EpisodeClearance>* clearances = nullptr);

/// summary.json for `results`: `header` (a JSON object's members, written as given),
/// one object per episode and the aggregate. Non-finite numbers are written as null.
/// With `clearances` (one per result), each episode also reports min_target_distance
/// [m], collided and collision_time, and the aggregate the smallest distance and the
/// number of episodes that collided.
std::string DockingSummaryJson(const std::string& header, const std::vector<DockingEpisodeResult>& results,
                               const std::vector<EpisodeClearance>* clearances = nullptr);

/// A JSON string literal for `s`.
std::string JsonString(const std::string& s);

}  // namespace safedock::apps
