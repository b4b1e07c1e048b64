#pragma once
/// @file
/// DockingTrainingConfig: everything a PPO training run on the docking task depends on.

#include <cstdint>
#include <string>

#include "safedock/common/config_schema.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/learning/rl/ppo_trainer.h"

namespace safedock::rl {

/// A training run: the task (scenario, observation), PPO's hyperparameters, the
/// rollout layout and the bookkeeping. Defaults: the paper's scenario and RLlib's PPO
/// defaults with the paper's overrides; 67 environments x 60 steps = 4020 samples
/// per iteration (RLlib's train batch of 4000 rounded up to whole 60-step episodes).
struct DockingTrainingConfig {
  std::string scenario_file;  ///< scenario YAML ("" = the paper's built-in scenario)
  DockingScenario scenario;   ///< loaded from scenario_file (or the default)
  DockingObservation observation = DockingObservation::kFull;  ///< what the policy sees (full: 37, seed: 18)
  /// How a funnel-off episode detects an exit (the paper's sampled component test by default).
  FunnelExitTest exit_test = FunnelExitTest::kSampledComponents;
  PpoTrainerConfig ppo;
  int iterations = 500;             ///< PPO iterations of the run (the paper's figures run to ~500)
  int num_environments = 67;        ///< environments stepped together (one rollout each per iteration)
  int steps_per_environment = 60;   ///< steps of each per iteration
  int evaluate_every = 10;          ///< iterations between evaluations (0: only before and after)
  int evaluation_episodes = 100;    ///< episodes per evaluation
  int checkpoint_every = 10;        ///< iterations between kept checkpoints (the last is always written)

  /// The paper's configuration.
  DockingTrainingConfig();
};

/// The limits of a training config, refused with the key, its line and the value: they
/// keep every size and product of sizes far inside int and the memory of a machine.
struct DockingTrainingLimits {
  static constexpr int kMaxIterations = 10'000'000;
  static constexpr int kMaxEnvironments = 10'000;
  /// num_environments x steps_per_environment: the samples of one iteration.
  static constexpr std::int64_t kMaxSamplesPerIteration = 1'000'000;
  static constexpr int kMaxEpochs = 10'000;
  static constexpr int kMaxEvaluationEpisodes = 100'000;
  static constexpr int kMaxHiddenLayers = 16;
  static constexpr int kMaxHiddenWidth = 4096;
  /// Weights and biases of one network, counted with kObservationBound inputs and
  /// kActionBound outputs (the docking task has at most 37 and 2 x 9).
  static constexpr std::int64_t kMaxNetworkParameters = 20'000'000;
  static constexpr int kObservationBound = 64;
  static constexpr int kActionBound = 18;
  /// evaluation_episodes x horizon / log period (0.1 s if the scenario logs nothing):
  /// the psi1 samples an evaluation with trajectories keeps.
  static constexpr double kMaxEvaluationSamples = 5e7;
};

/// The training config's schema: every key of its YAML file (kind, range, units, doc),
/// in file order. It drives ParseDockingTrainingConfig, DockingTrainingConfigToYaml,
/// ValidateDockingTrainingConfig (before the checks across fields), the Python
/// properties of safedock.TrainingConfig and the settings table of docs/learning.md.
const config::FieldTable<DockingTrainingConfig>& DockingTrainingConfigFields();
/// The Markdown settings table of docs/learning.md ("The training config"): key,
/// default, range, units and meaning of every field.
std::string DockingTrainingConfigSettingsTable();

/// Reads a training config from YAML text; keys left out keep their defaults, a
/// relative scenario path is taken relative to `base_dir`. Throws
/// std::invalid_argument "<source>:<line>: <key> ..." for unknown keys, keys given
/// twice, wrong types and out-of-range values (and the scenario file's own errors).
DockingTrainingConfig ParseDockingTrainingConfig(const std::string& yaml, const std::string& source,
                                                 const std::string& base_dir);
/// Reads a training config file (as ParseDockingTrainingConfig).
DockingTrainingConfig LoadDockingTrainingConfig(const std::string& path);
/// The config as YAML that ParseDockingTrainingConfig reads back identically (the
/// scenario inlined as a file name only if it came from one).
std::string DockingTrainingConfigToYaml(const DockingTrainingConfig& config);
/// Throws std::invalid_argument "training config: <key> = <value> is out of range,
/// expected <range>" for an out-of-range field (the messages of the reader, without a
/// line), and for sizes whose products exceed DockingTrainingLimits.
void ValidateDockingTrainingConfig(const DockingTrainingConfig& config);

}  // namespace safedock::rl
