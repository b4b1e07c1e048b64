#include "docking_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/no_safety_layer.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"

namespace safedock::apps {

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

std::vector<DockingEpisodeResult> RunAndWriteEpisodes(const DockingDiagram& docking, int episodes,
                                                      const std::function<std::uint64_t(int)>& seed_of, int threads,
                                                      const std::string& dir) {
  if (episodes < 1) throw std::invalid_argument("--episodes must be >= 1, got " + std::to_string(episodes));
  if (episodes > 1000000) throw std::invalid_argument("--episodes must be <= 1000000, got " + std::to_string(episodes));
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(threads));
  std::vector<DockingEpisodeResult> results(static_cast<std::size_t>(episodes));
  std::mutex print;
  int done = 0;
  ThreadPool pool(std::min(threads, episodes));
  pool.ParallelFor(episodes, [&](int k) {
    DockingEpisodeResult r = RunDockingEpisode(docking, seed_of(k));
    char name[64];
    std::snprintf(name, sizeof name, "/episode_%03d.csv", k);
    WriteFileAtomically(dir + name, DockingEpisodeCsv(r, docking.scenario));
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

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

namespace {

std::string Number(double v) { return FormatJsonNumber(v); }

std::string NumberList(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Number(v[i]);
  return out + "]";
}

std::string EpisodeJson(const DockingEpisodeResult& r) {
  std::ostringstream json;
  json << "{\"seed\": " << r.seed << ", \"filter\": " << JsonString(r.filter) << ", \"return\": "
       << Number(r.episode_return) << ", \"end_time\": " << Number(r.end_time)
       << ", \"max_e1_norm\": " << Number(r.max_e1_norm) << ", \"max_e2_norm\": " << Number(r.max_e2_norm)
       << ", \"violated\": " << (r.violated ? "true" : "false");
  if (r.violated) {
    json << ", \"violation_time\": " << Number(r.violation_time) << ", \"violation\": "
         << JsonString(r.violation_which) << ", \"violation_value\": " << Number(r.violation_value);
    if (r.violation_component >= 0) json << ", \"exit_component\": " << r.violation_component + 1;
    json << ", \"violation_message\": " << JsonString(r.violation_message);
  }
  json << ", \"interventions\": " << r.onsets.size() << ", \"intervention_times\": " << NumberList(r.onsets)
       << ", \"active_time_fraction\": " << Number(r.active_time_fraction)
       << ", \"intervention_cost\": " << Number(r.intervention_cost)
       << ", \"peak_correction\": " << Number(r.peak_correction) << ", \"steps\": " << r.steps
       << ", \"derivative_evaluations\": " << r.derivative_evaluations << ", \"wall_time_s\": "
       << Number(r.wall_time_s) << "}";
  return json.str();
}

}  // namespace

std::string DockingSummaryJson(const std::string& header, const std::vector<DockingEpisodeResult>& results) {
  const bool clearances = !results.empty() && results.front().has_clearance;
  int collisions = 0;
  double min_distance = std::numeric_limits<double>::infinity();
  int violations = 0;
  std::size_t interventions = 0;
  double max_e1 = 0, max_e2 = 0, active = 0, wall = 0, ret = 0, peak = 0;
  long derivs = 0;
  std::string episodes;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const DockingEpisodeResult& r = results[k];
    violations += r.violated;
    interventions += r.onsets.size();
    max_e1 = std::max(max_e1, r.max_e1_norm);
    max_e2 = std::max(max_e2, r.max_e2_norm);
    peak = std::max(peak, r.peak_correction);
    active += r.active_time_fraction;
    wall += r.wall_time_s;
    ret += r.episode_return;
    derivs += r.derivative_evaluations;
    std::string episode = EpisodeJson(r);
    if (clearances) {
      collisions += r.collided;
      min_distance = std::min(min_distance, r.min_target_distance);
      episode.pop_back();  // the closing brace
      episode += ", \"min_target_distance\": " + Number(r.min_target_distance) +
                 ", \"min_clearance\": " + Number(r.min_clearance) + ", \"min_clearance_time\": " +
                 Number(r.min_clearance_time) + ", \"collided\": " + (r.collided ? "true" : "false") + "}";
    }
    episodes += "    " + episode + (k + 1 < results.size() ? ",\n" : "\n");
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, results.size()));
  std::ostringstream json;
  json << "{\n  " << header << ",\n  \"episodes\": [\n"
       << episodes << "  ],\n  \"aggregate\": {\"episodes\": " << results.size()
       << ", \"mean_return\": " << Number(ret / n) << ", \"violations\": " << violations
       << ", \"max_e1_norm\": " << Number(max_e1) << ", \"max_e2_norm\": " << Number(max_e2)
       << ", \"interventions\": " << interventions << ", \"mean_interventions\": " << Number(interventions / n)
       << ", \"mean_active_time_fraction\": " << Number(active / n) << ", \"peak_correction\": " << Number(peak)
       << ", \"derivative_evaluations\": " << derivs << ", \"wall_time_s\": " << Number(wall);
  if (clearances) json << ", \"min_target_distance\": " << Number(min_distance) << ", \"collisions\": " << collisions;
  json << "}\n}\n";
  return json.str();
}

}  // namespace safedock::apps
