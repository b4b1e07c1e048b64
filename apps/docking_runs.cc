#include "docking_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "exit_codes.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/input_file.h"
#include "safedock/common/format.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/docking_episode_figures.h"
#include "safedock/diagrams/docking/no_safety_layer.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"

namespace safedock::apps {

std::string FilterOptionHelp() {
  return "the safety filter: " + SafetyLayerRegistry::Global().NamesText() + " (docs/control.md)";
}

void ApplyGuardOptions(const std::string& funnel, const std::string& filter, DockingScenario* scenario) {
  if (!funnel.empty() && funnel != "on" && funnel != "off") {
    throw std::invalid_argument("--funnel is '" + funnel + "', expected on or off");
  }
  const SafetyFilterChoice none(kNoSafetyFilterName);
  if (filter.empty()) {  // --funnel alone: off is unguarded; on keeps a guard, or takes the paper's
    if (!funnel.empty()) scenario->safety_filter = FunnelSwitched(scenario->safety_filter, funnel == "on");
    return;
  }
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  if (registry.Find(filter) == nullptr) {
    throw std::invalid_argument("--filter is '" + filter + "', expected " + registry.NamesText());
  }
  const bool guarded = SafetyFilterChoice(filter).guarded();
  if (funnel == "off" && guarded) {
    throw std::invalid_argument("--funnel off contradicts --filter " + filter + " (use --filter " + none.kind +
                                ", or drop --funnel)");
  }
  if (funnel == "on" && !guarded) throw std::invalid_argument("--funnel on contradicts --filter " + filter);
  if (filter != scenario->safety_filter.kind) scenario->safety_filter = SafetyFilterChoice(filter);
}

void ApplyGuardOptionsOf(const std::string& funnel, const std::string& filter, DockingScenario* scenario) {
  AsUsageError([&] { ApplyGuardOptions(funnel, filter, scenario); });
}

DockingScenario LoadScenarioFile(const std::string& path) {
  RequireRegularFile(path, "scenario file");
  return LoadDockingScenario(path);
}

void CheckEpisodeOptions(int episodes, int threads) {
  if (episodes < 1) throw UsageError("--episodes must be >= 1, got " + std::to_string(episodes));
  if (episodes > 1000000) throw UsageError("--episodes must be <= 1000000, got " + std::to_string(episodes));
  if (threads < 1) throw UsageError("--threads must be >= 1, got " + std::to_string(threads));
}

std::vector<DockingEpisodeResult> RunAndWriteEpisodes(const DockingDiagram& docking, int episodes,
                                                      const std::function<std::uint64_t(int)>& seed_of, int threads,
                                                      const std::string& dir) {
  CheckEpisodeOptions(episodes, threads);
  std::vector<DockingEpisodeResult> results(static_cast<std::size_t>(episodes));
  std::mutex print;
  int done = 0;
  ThreadPool pool(std::min(threads, episodes));
  pool.ParallelFor(episodes, [&](int k) {
    DockingEpisodeResult r = RunDockingEpisode(docking, seed_of(k));
    WriteFileAtomically(DockingEpisodeCsvName(dir, k), DockingEpisodeCsv(r, docking.scenario));
    r.log = VectorLog();  // the CSV holds it; keep memory flat
    const std::lock_guard<std::mutex> lock(print);
    ++done;
    std::printf("  episode %d (%d/%d, seed %llu): return %.3f, max|e1| %.3f, max|e2| %.3f, %zu interventions, "
                "active %.1f%%, %s, %.1f ms\n",
                k, done, episodes, static_cast<unsigned long long>(r.seed), r.episode_return, r.max_e1_norm,
                r.max_e2_norm, r.onsets.size(), 100.0 * r.active_time_fraction,
                r.violated ? ("LEFT THE FUNNEL at t = " + FormatDouble(r.violation_time) + " s").c_str()
                           : "inside the funnel",
                1e3 * r.wall_time_s);
    std::fflush(stdout);
    results[static_cast<std::size_t>(k)] = std::move(r);
  });
  return results;
}

}  // namespace safedock::apps
