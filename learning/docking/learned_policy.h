#pragma once
/// @file
/// LearnedPolicy: a trained actor-critic as a Policy block's policy, and loading one from a checkpoint.

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/systems/control/policy.h"

namespace safedock::rl {

/// A trained ActorCritic's policy network as a Policy, so that a SampledPolicy block
/// runs it inside any docking diagram. Act() computes exactly what the learner's
/// rollouts compute for one environment: the (optionally normalised) observation
/// through the float policy network, the mean action (deterministic, as in
/// evaluations) or mean + exp(log_std) z with z a standard normal draw from the
/// caller's generator (stochastic), clipped to [-1, 1] and scaled to [lower, upper]
/// as DiagramEnvironment scales a learner's action. The model is shared and never
/// modified: Act() is const and thread-safe (its workspace is per thread) and does not
/// allocate after a thread's first call.
class LearnedPolicy final : public Policy {
 public:
  /// Runs `model` (not null) with action bounds `lower`, `upper` (the model's action
  /// size, lower < upper, finite; plant-input units). Throws std::invalid_argument.
  LearnedPolicy(std::shared_ptr<const ActorCritic> model, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                bool deterministic = true);

  int observation_size() const override { return model_->observation_size(); }
  int action_size() const override { return model_->action_size(); }
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;

  /// The model.
  const ActorCritic& model() const { return *model_; }
  /// Whether Act() returns the mean action.
  bool deterministic() const { return deterministic_; }

 private:
  std::shared_ptr<const ActorCritic> model_;
  Eigen::VectorXd lower_, upper_;
  bool deterministic_;
};

/// A trained docking policy read from a `safedock train` checkpoint, with what it was
/// trained on.
struct TrainedDockingPolicy {
  std::shared_ptr<const LearnedPolicy> policy;  ///< scaled to `scenario`'s action bounds
  DockingScenario scenario;                     ///< the training scenario
  DockingObservation observation = DockingObservation::kFull;  ///< what the policy observes
  FunnelExitTest exit_test = FunnelExitTest::kSampledComponents;  ///< the training's exit test
  int iteration = 0;                            ///< training iterations done
  std::uint64_t evaluation_seed = 0;            ///< the seed of the training's evaluations (RunEpisodes)

  /// The policy generator's seed that makes episode `episode` of a docking diagram draw
  /// the actions of evaluation episode `episode` of RunEpisodes(seed): EpisodeNoiseSeed.
  static std::uint64_t EpisodeSeed(std::uint64_t seed, int episode);

  /// The options a docking diagram running this policy needs.
  DockingLoopOptions LoopOptions() const { return DockingLoopOptions{observation, exit_test, nullptr, nullptr}; }
};

/// Reads the checkpoint at `path` (kind safedock-docking-training). Throws
/// std::runtime_error or std::invalid_argument naming the file and the section for an
/// unreadable, corrupt or wrong-kind checkpoint, and for one whose scenario or config
/// section is empty (it would parse as the defaults, not as what the policy was trained on).
TrainedDockingPolicy LoadTrainedDockingPolicy(const std::string& path, bool deterministic = true);
/// As LoadTrainedDockingPolicy, from a checkpoint already read (Checkpoint::Parse);
/// messages name checkpoint.source().
TrainedDockingPolicy ReadTrainedDockingPolicy(const Checkpoint& checkpoint, bool deterministic = true);

}  // namespace safedock::rl
