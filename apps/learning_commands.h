#pragma once
/// @file
/// `safedock train`, `evaluate`, `experiment` and `validate pendulum`: the learning commands.

#include <cstdint>
#include <optional>
#include <string>

namespace safedock::apps {

/// Options shared by train and experiment.
struct TrainOptions {
  std::string config;                  ///< training config YAML; empty: the seed's defaults
  std::string funnel;                  ///< on | off | "" (the scenario's)
  std::optional<int> iterations;       ///< overrides the config
  std::optional<std::uint64_t> seed;   ///< overrides the config
  std::string out_dir = "results/train";
  std::string resume;                  ///< checkpoint to continue from
  int threads = 2;
};

/// Options of `safedock evaluate`.
struct EvaluateOptions {
  std::string policy;                  ///< checkpoint file
  std::string funnel;                  ///< on | off | "" (as trained)
  int episodes = 100;
  int threads = 2;
  std::string out_dir = "results/evaluate";
};

/// Trains (or resumes) one run; writes the run folder (see DockingTrainingRun).
int RunTrain(const TrainOptions& options);
/// Runs the checkpoint's policy for `episodes` episodes; writes episode CSVs and summary.json.
int RunEvaluate(const EvaluateOptions& options);
/// Trains with and without the funnel from the same seed and writes DIR/report.md with figures.
int RunExperiment(const TrainOptions& options);
/// Trains PPO on Pendulum-v1 for `steps` steps and compares with rl-baselines3-zoo's published result.
int RunValidatePendulum(const std::string& out_dir, std::uint64_t seed, long steps, int threads);

}  // namespace safedock::apps
