#pragma once
/// @file
/// What `safedock simulate` and `safedock evaluate` share: guard options, episodes on
/// threads, the episode CSVs.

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
/// The help text of `--filter`: the registered names (SafetyLayerRegistry).
std::string FilterOptionHelp();

/// ApplyGuardOptions, its refusals as UsageError (they are refusals of options).
void ApplyGuardOptionsOf(const std::string& funnel, const std::string& filter, DockingScenario* scenario);

/// LoadDockingScenario(path) for a scenario named on the command line, refusing a path
/// that is not a regular file first (a FIFO would block the reading for ever).
DockingScenario LoadScenarioFile(const std::string& path);

/// Throws UsageError unless 1 <= episodes <= 1000000 and threads >= 1.
void CheckEpisodeOptions(int episodes, int threads);

/// Runs `episodes` episodes of `docking` on `threads` threads, episode k with the
/// policy seed seed_of(k); writes DIR/episode_NNN.csv for each, prints a line per episode and
/// returns the results in episode order (their logs emptied: the CSVs hold them).
std::vector<DockingEpisodeResult> RunAndWriteEpisodes(const DockingDiagram& docking, int episodes,
                                                      const std::function<std::uint64_t(int)>& seed_of, int threads,
                                                      const std::string& dir);

}  // namespace safedock::apps
