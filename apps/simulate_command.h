#pragma once
/// @file
/// `safedock simulate`, `safedock graph` and `safedock config`: the docking loop.

#include <cstdint>
#include <string>

namespace safedock::apps {

/// Options of `safedock simulate`.
struct SimulateOptions {
  std::string config;          ///< scenario YAML; empty: the built-in (seed's) scenario
  std::string policy = "random";  ///< zero | random
  std::string funnel = "on";      ///< on | off (overrides the scenario)
  int episodes = 10;
  std::uint64_t seed = 0;      ///< episode k uses seed + k
  std::string out_dir = "results/simulate";
};

/// Runs the episodes; writes DIR/episode_NNN.csv, DIR/summary.json and figures.
int RunSimulate(const SimulateOptions& options);
/// Prints the docking diagram of the scenario (default if `config` is empty) as GraphViz.
int RunGraph(const std::string& config, const std::string& funnel);
/// Prints the built-in scenario as YAML.
int RunConfig();

}  // namespace safedock::apps
