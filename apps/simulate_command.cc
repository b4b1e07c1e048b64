#include "simulate_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "gnuplot.h"
#include "safedock/common/atomic_file.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock::apps {

namespace {

DockingScenario ScenarioFrom(const std::string& config, const std::string& funnel) {
  DockingScenario scenario = config.empty() ? DockingScenario() : LoadDockingScenario(config);
  if (funnel == "on") scenario.funnel_enabled = true;
  else if (funnel == "off") scenario.funnel_enabled = false;
  else if (!funnel.empty()) throw std::invalid_argument("--funnel is '" + funnel + "', expected on or off");
  return scenario;
}

std::shared_ptr<const Policy> PolicyFrom(const std::string& name, const DockingScenario& s) {
  if (name == "zero") return std::make_shared<ZeroPolicy>(18, 9);
  if (name == "random") return std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
  throw std::invalid_argument("--policy is '" + name + "', expected zero or random");
}

std::string JsonList(const std::vector<double>& v) {
  std::ostringstream out;
  out.precision(10);
  out << "[";
  for (size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << "]";
  return out.str();
}

// 1-based column of `name` in the episode CSV (t, LogColumns(), funnel_radius).
int CsvColumn(const std::string& name) {
  if (name == "t") return 1;
  const auto& c = DockingDiagram::LogColumns();
  const auto it = std::find(c.begin(), c.end(), name);
  if (it != c.end()) return static_cast<int>(it - c.begin()) + 2;
  if (name == "funnel_radius") return static_cast<int>(c.size()) + 2;
  throw std::logic_error("no CSV column " + name);
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int RunSimulate(const SimulateOptions& options) {
  namespace fs = std::filesystem;
  if (options.episodes < 1) throw std::invalid_argument("--episodes must be >= 1");
  const DockingScenario scenario = ScenarioFrom(options.config, options.funnel);
  if (scenario.log_period <= 0.0) {
    throw std::invalid_argument("safedock simulate writes trajectories: the scenario's log_period must be > 0");
  }
  const DockingDiagram docking = MakeDockingDiagram(scenario, PolicyFrom(options.policy, scenario));
  fs::create_directories(options.out_dir);
  const std::string dir = options.out_dir;
  std::vector<DockingEpisodeResult> results;
  std::printf("simulating %d episode(s) of %.0f s, funnel %s, %s policy, seeds %llu..%llu\n", options.episodes,
              scenario.horizon, scenario.funnel_enabled ? "on" : "off", options.policy.c_str(),
              static_cast<unsigned long long>(options.seed),
              static_cast<unsigned long long>(options.seed + options.episodes - 1));
  for (int k = 0; k < options.episodes; ++k) {
    DockingEpisodeResult r = RunDockingEpisode(docking, options.seed + k);
    char name[64];
    std::snprintf(name, sizeof name, "/episode_%03d.csv", k);
    WriteFileAtomically(dir + name, DockingEpisodeCsv(r, scenario));
    std::printf("  episode %d/%d (seed %llu): max|e1| %.3f, max|e2| %.3f, %zu interventions, active %.1f%%, %s, %.1f ms\n",
                k + 1, options.episodes, static_cast<unsigned long long>(r.seed), r.max_e1_norm, r.max_e2_norm,
                r.onsets.size(), 100.0 * r.active_time_fraction,
                r.violated ? ("LEFT THE FUNNEL at t = " + std::to_string(r.violation_time)).c_str() : "inside the funnel",
                1e3 * r.wall_time_s);
    std::fflush(stdout);
    r.log = VectorLog();  // the CSV holds it; keep memory flat
    results.push_back(std::move(r));
  }

  // summary.json: per episode and aggregated.
  std::ostringstream json;
  json.precision(10);
  int violations = 0;
  size_t interventions = 0;
  double max_e1 = 0, max_e2 = 0, active = 0, wall = 0;
  long derivs = 0;
  json << "{\n  \"scenario\": {\"funnel\": " << (scenario.funnel_enabled ? "true" : "false")
       << ", \"policy\": " << JsonString(options.policy) << ", \"horizon\": " << scenario.horizon
       << ", \"lambda\": " << scenario.lambda << ", \"dwell_time\": " << scenario.dwell_time
       << ", \"config\": " << JsonString(options.config.empty() ? "built-in" : options.config) << "},\n"
       << "  \"episodes\": [\n";
  for (size_t k = 0; k < results.size(); ++k) {
    const DockingEpisodeResult& r = results[k];
    violations += r.violated;
    interventions += r.onsets.size();
    max_e1 = std::max(max_e1, r.max_e1_norm);
    max_e2 = std::max(max_e2, r.max_e2_norm);
    active += r.active_time_fraction;
    wall += r.wall_time_s;
    derivs += r.derivative_evaluations;
    json << "    {\"seed\": " << r.seed << ", \"end_time\": " << r.end_time << ", \"max_e1_norm\": " << r.max_e1_norm
         << ", \"max_e2_norm\": " << r.max_e2_norm << ", \"violated\": " << (r.violated ? "true" : "false");
    if (r.violated) {
      json << ", \"violation_time\": " << r.violation_time << ", \"violation\": " << JsonString(r.violation_which)
           << ", \"violation_value\": " << r.violation_value;
    }
    json << ", \"interventions\": " << r.onsets.size() << ", \"intervention_times\": " << JsonList(r.onsets)
         << ", \"active_time_fraction\": " << r.active_time_fraction << ", \"steps\": " << r.steps
         << ", \"derivative_evaluations\": " << r.derivative_evaluations << ", \"wall_time_s\": " << r.wall_time_s
         << "}" << (k + 1 < results.size() ? "," : "") << "\n";
  }
  const double n = static_cast<double>(results.size());
  json << "  ],\n  \"aggregate\": {\"episodes\": " << results.size() << ", \"violations\": " << violations
       << ", \"max_e1_norm\": " << max_e1 << ", \"max_e2_norm\": " << max_e2
       << ", \"interventions\": " << interventions << ", \"mean_interventions\": " << interventions / n
       << ", \"mean_active_time_fraction\": " << active / n << ", \"derivative_evaluations\": " << derivs
       << ", \"wall_time_s\": " << wall << "}\n}\n";
  WriteFileAtomically(dir + "/summary.json", json.str());

  // Figures: the arm's tracking in episode 0 with the funnel bounds (seed's Fig. 5);
  // |e2| of every episode against the lambda band (seed's Fig. 2b).
  const std::string first = GnuplotQuote(dir + "/episode_000.csv");
  std::string arm = "set terminal pngcairo size 1200,900\nset output " + GnuplotQuote(dir + "/arm_tracking.png") +
                    "\nset datafile separator ','\nset multiplot layout 3,1 title 'Arm joints with reference and "
                    "funnel bounds (episode 0)'\nset grid\nset key outside right\n";
  const char* joints[3] = {"theta1", "psi1", "theta2"};
  for (int j = 0; j < 3; ++j) {
    const int q = CsvColumn(joints[j]), ref = CsvColumn(std::string(joints[j]) + "_ref"), rad = CsvColumn("funnel_radius");
    arm += "set ylabel '" + std::string(joints[j]) + " [rad]'\n" + (j == 2 ? "set xlabel 't [s]'\n" : "") + "plot " +
           first + " using 1:(column(" + std::to_string(ref) + ")-column(" + std::to_string(rad) + ")):(column(" +
           std::to_string(ref) + ")+column(" + std::to_string(rad) +
           ")) with filledcurves fc rgb '#dde8f5' title 'funnel', '' using 1:" + std::to_string(ref) +
           " with lines lw 2 dt 2 lc rgb '#333333' title 'reference', '' using 1:" + std::to_string(q) +
           " with lines lw 2 lc rgb '#c0392b' title '" + joints[j] + "'\n";
  }
  arm += "unset multiplot\n";
  RunGnuplot(arm, "the arm tracking figure");
  std::string e2 = "set terminal pngcairo size 1000,500\nset output " + GnuplotQuote(dir + "/e2_norm.png") +
                   "\nset datafile separator ','\nset grid\nset xlabel 't [s]'\nset ylabel '|e2|'\nset yrange [0:1.05]\n"
                   "set title '|e2| of every episode; the funnel acts above lambda = " +
                   std::to_string(scenario.lambda).substr(0, 4) + "'\nset object 1 rect from graph 0, first " +
                   std::to_string(scenario.lambda) + " to graph 1, first 1 fc rgb '#f5dddd' behind\nplot ";
  for (int k = 0; k < options.episodes; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/episode_%03d.csv", k);
    e2 += std::string(k ? ", " : "") + GnuplotQuote(dir + name) + " using 1:" + std::to_string(CsvColumn("e2_norm")) + " with lines lw 1 notitle";
  }
  e2 += "\n";
  RunGnuplot(e2, "the |e2| figure");
  std::printf("%d violation(s), %zu intervention(s) in %d episode(s); %.1f ms per episode\n", violations, interventions,
              options.episodes, 1e3 * wall / n);
  std::printf("results in %s: episode_NNN.csv summary.json arm_tracking.png e2_norm.png\n", dir.c_str());
  return 0;
}

int RunGraph(const std::string& config, const std::string& funnel) {
  const DockingScenario scenario = ScenarioFrom(config, funnel);
  const DockingDiagram docking = MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(18, 9));
  std::cout << docking.diagram->GetGraphvizString();
  return 0;
}

int RunConfig() {
  std::cout << DockingScenarioToYaml(DockingScenario());
  return 0;
}

}  // namespace safedock::apps
