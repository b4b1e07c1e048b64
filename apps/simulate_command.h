#pragma once
/// @file
/// `safedock simulate`, `safedock graph` and `safedock config`: the docking loop.

#include <cstdint>
#include <optional>
#include <string>

namespace safedock::apps {

class CommandRegistry;

/// Options of `safedock simulate`.
struct SimulateOptions {
  std::string config;          ///< scenario YAML; empty: the built-in (the paper's) scenario
  std::string policy = "random";  ///< zero | random | a `safedock train` checkpoint
  bool deterministic = false;     ///< a checkpoint's policy acts with its mean (default: samples, as training evaluates)
  std::string funnel;             ///< on | off | "" (the scenario's)
  std::string filter;             ///< a SafetyLayerRegistry name, or "" (the scenario's)
  int episodes = 10;
  int threads = 1;                ///< episodes run in parallel (the command line's default: the cores available)
  /// zero/random: episode k uses seed + k (default 0); a checkpoint: episode k draws
  /// the actions of evaluation episode k of RunEpisodes(seed) (default: the training's
  /// evaluation seed, so that evaluate reproduces the training's evaluations).
  std::optional<std::uint64_t> seed;
  bool figures = true;            ///< write arm_tracking.png and e2_norm.png
  std::string out_dir = "results/simulate";
  /// A `safedock verify` worst-episode folder to replay (then the options above but
  /// out_dir and figures do not apply).
  std::string replay;
};

/// Runs the episodes; writes DIR/episode_NNN.csv, DIR/summary.json and figures.
int RunSimulate(const SimulateOptions& options);
/// Prints the docking diagram of the scenario (default if `config` is empty) as GraphViz.
int RunGraph(const std::string& config, const std::string& funnel, const std::string& filter);
/// Prints the built-in scenario as YAML.
int RunConfig();

/// Adds `safedock simulate`, `simulate open-loop`, `graph` and `config` to `registry`.
void AddSimulateCommands(CommandRegistry& registry);

}  // namespace safedock::apps
