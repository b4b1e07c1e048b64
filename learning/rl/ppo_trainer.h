#pragma once
/// @file
/// PpoTrainer: PPO iterations (collect, GAE, update) and the learner's checkpointable state.

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/ppo_update.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {

class Checkpoint;

/// Everything a PPO learner's result depends on besides the environment. Defaults
/// are RLlib's PPO defaults with the seed paper's overrides (lr 1e-4, gamma 0.9,
/// initial KL coefficient 0.1).
struct PpoTrainerConfig {
  double gamma = 0.9;    ///< discount, in [0, 1]
  double lambda = 1.0;   ///< GAE lambda, in [0, 1]
  ActorCriticConfig model;
  PpoUpdateConfig update;
  std::uint64_t seed = 0;  ///< network initialisation and SGD shuffling streams
};

/// What one iteration did.
struct IterationStats {
  int iteration = 0;                ///< 1 for the first
  long samples = 0;                 ///< environment steps this iteration
  long total_samples = 0;           ///< environment steps so far
  int episodes = 0;                 ///< episodes that ended this iteration
  double mean_return = 0.0;         ///< over those episodes (NaN if none)
  double mean_length = 0.0;         ///< over those episodes (NaN if none)
  EpisodeMetrics metric_means;      ///< the environments' metrics averaged over those episodes
  PpoUpdateStats update;            ///< the PPO update's statistics
  double collect_seconds = 0.0;     ///< wall time of the collection
  double update_seconds = 0.0;      ///< wall time of GAE and the update
  std::vector<EpisodeRecord> episode_records;  ///< the episodes that ended this iteration
  /// The mean of metric `name` (NaN if absent).
  double Metric(const std::string& name) const;
};

/// Owns the actor-critic, the PPO updater (two Adams, KL coefficient) and the
/// iteration count; a RolloutCollector supplies the samples. Iteration k's SGD
/// shuffling draws from DeriveSeed({seed, k, 2^62}), so a run restored from a
/// checkpoint continues exactly as it would have.
class PpoTrainer {
 public:
  /// A learner for `observation_size` -> `action_size` networks initialised from
  /// config.seed. Throws std::invalid_argument for an invalid config.
  PpoTrainer(const PpoTrainerConfig& config, int observation_size, int action_size);

  /// One iteration: collect, update the observation statistics (if enabled), GAE,
  /// one PPO update. Throws whatever collection or update throws.
  IterationStats RunIteration(RolloutCollector& collector);

  /// Iterations done.
  int iteration() const { return iteration_; }
  /// Environment steps so far.
  long total_samples() const { return total_samples_; }
  const PpoTrainerConfig& config() const { return config_; }
  ActorCritic& model() { return model_; }
  const ActorCritic& model() const { return model_; }
  PpoUpdater& updater() { return updater_; }

  /// Adds the learner's state to `checkpoint`: sections "learner" (iteration,
  /// samples, KL coefficient), "model", "policy_adam", "value_adam".
  void AddToCheckpoint(Checkpoint* checkpoint) const;
  /// Restores what AddToCheckpoint wrote. Throws std::runtime_error naming the
  /// section and reason if it is malformed or does not fit this learner (network
  /// sizes, activation, normalisation).
  void RestoreFromCheckpoint(const Checkpoint& checkpoint);

 private:
  PpoTrainerConfig config_;
  ActorCritic model_;
  PpoUpdater updater_;
  int iteration_ = 0;
  long total_samples_ = 0;
  Rollout rollout_;
};

}  // namespace safedock::rl
