#include "safedock/diagrams/docking/docking_summary.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace safedock {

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

std::string DockingSummaryJson(const std::string& header_json, const std::vector<DockingEpisodeResult>& results) {
  Json summary = Json::parse(header_json, nullptr, /*allow_exceptions=*/false);
  if (!summary.is_object()) throw std::invalid_argument("DockingSummaryJson: the header is not a JSON object: " + header_json);
  Json episodes = Json::array();
  for (const DockingEpisodeResult& r : results) episodes.push_back(EpisodeJson(r));
  summary["episodes"] = std::move(episodes);
  summary["aggregate"] = AggregateJson(results);
  return summary.dump(2) + "\n";
}

}  // namespace safedock
