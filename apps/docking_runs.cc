#include "docking_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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

namespace {

using Json = nlohmann::ordered_json;

Json EpisodeJson(const DockingEpisodeResult& r) {
  Json json = {{"seed", r.seed},           {"filter", r.filter},           {"return", r.episode_return},
               {"end_time", r.end_time},   {"max_e1_norm", r.max_e1_norm}, {"max_e2_norm", r.max_e2_norm},
               {"violated", r.violated}};
  if (r.violated) {
    json["violation_time"] = r.violation_time;
    json["violation"] = r.violation_which;
    json["violation_value"] = r.violation_value;
    if (r.violation_component >= 0) json["exit_component"] = r.violation_component + 1;
    json["violation_message"] = r.violation_message;
  }
  json["interventions"] = r.onsets.size();
  json["intervention_times"] = r.onsets;
  json["active_time_fraction"] = r.active_time_fraction;
  json["intervention_cost"] = r.intervention_cost;
  json["peak_correction"] = r.peak_correction;
  json["steps"] = r.steps;
  json["derivative_evaluations"] = r.derivative_evaluations;
  json["wall_time_s"] = r.wall_time_s;
  if (r.has_clearance) {
    json["min_target_distance"] = r.min_target_distance;
    json["min_clearance"] = r.min_clearance;
    json["min_clearance_time"] = r.min_clearance_time;
    json["collided"] = r.collided;
  }
  return json;
}

Json AggregateJson(const std::vector<DockingEpisodeResult>& results) {
  int violations = 0, collisions = 0;
  std::size_t interventions = 0;
  double max_e1 = 0, max_e2 = 0, active = 0, wall = 0, ret = 0, peak = 0;
  double min_distance = std::numeric_limits<double>::infinity();
  long derivs = 0;
  for (const DockingEpisodeResult& r : results) {
    violations += r.violated;
    interventions += r.onsets.size();
    max_e1 = std::max(max_e1, r.max_e1_norm);
    max_e2 = std::max(max_e2, r.max_e2_norm);
    peak = std::max(peak, r.peak_correction);
    active += r.active_time_fraction;
    wall += r.wall_time_s;
    ret += r.episode_return;
    derivs += r.derivative_evaluations;
    collisions += r.collided;
    min_distance = std::min(min_distance, r.min_target_distance);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, results.size()));
  Json json = {{"episodes", results.size()},
               {"mean_return", ret / n},
               {"violations", violations},
               {"max_e1_norm", max_e1},
               {"max_e2_norm", max_e2},
               {"interventions", interventions},
               {"mean_interventions", static_cast<double>(interventions) / n},
               {"mean_active_time_fraction", active / n},
               {"peak_correction", peak},
               {"derivative_evaluations", derivs},
               {"wall_time_s", wall}};
  if (!results.empty() && results.front().has_clearance) {
    json["min_target_distance"] = min_distance;
    json["collisions"] = collisions;
  }
  return json;
}

}  // namespace

std::string DockingSummaryJson(const nlohmann::ordered_json& header, const std::vector<DockingEpisodeResult>& results) {
  Json summary = header;
  Json episodes = Json::array();
  for (const DockingEpisodeResult& r : results) episodes.push_back(EpisodeJson(r));
  summary["episodes"] = std::move(episodes);
  summary["aggregate"] = AggregateJson(results);
  return summary.dump(2) + "\n";
}

}  // namespace safedock::apps
