#pragma once
/// @file
/// RolloutCollector: what the PPO update consumes (a Rollout) and the interface that produces it.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "safedock/learning/environments/environment.h"
#include "safedock/learning/rl/derive_seed.h"
#include "safedock/learning/rl/gae.h"
#include "safedock/learning/rl/ppo_loss.h"

namespace safedock::rl {

class ActorCritic;
class VectorEnvironment;

/// One finished episode.
struct EpisodeRecord {
  std::uint64_t seed = 0;        ///< the environment's reset seed
  double episode_return = 0.0;   ///< sum of rewards
  int length = 0;                ///< steps
  bool terminated = false;       ///< ended in a terminal state (else truncated by the time limit)
  EpisodeMetrics metrics;        ///< what the environment reported
};

/// One iteration's samples. `batch` holds the network inputs, actions and behaviour
/// policy values of every step (column j = transitions[j]); its advantages and
/// returns are filled by the learner (GAE). Samples are ordered environment by
/// environment, in time order within each.
struct Rollout {
  PpoBatch batch;
  std::vector<Transition> transitions;
  Eigen::MatrixXd raw_observations;    ///< the observations before normalisation (d_obs x n)
  std::vector<EpisodeRecord> episodes;  ///< episodes that finished during the collection
  /// Number of samples.
  Eigen::Index size() const { return batch.actions.cols(); }
};

/// Produces one iteration's samples for a learner. The learner only sees this
/// interface: a distributed collector (e.g. one per MPI rank) can replace the local
/// one without touching PPO's maths.
class RolloutCollector {
 public:
  virtual ~RolloutCollector() = default;
  /// Collects the samples of `iteration` acting with `model` (read only but for its
  /// networks' forward workspace). Deterministic for (model, iteration, the
  /// collector's seed).
  virtual void Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) = 0;
};

/// Steps a VectorEnvironment: every environment starts a fresh episode at the
/// beginning of each iteration and takes `steps_per_environment` steps, starting a
/// new episode whenever one ends; the last step of each is marked truncated (cut
/// mid-episode, the learner bootstraps from V) unless it ended its episode. Actions
/// are drawn from the Gaussian (explore) or are its mean. Seeds: episode j of
/// environment i in iteration k resets with DeriveSeed({seed, k, i, j}); its action
/// noise comes from the stream DeriveSeed({seed, k, i, 2^63}). Results do not depend
/// on the thread count.
class VectorRolloutCollector final : public RolloutCollector {
 public:
  /// Over `environments` (must outlive the collector).
  VectorRolloutCollector(VectorEnvironment& environments, int steps_per_environment, std::uint64_t seed,
                         bool explore = true);
  void Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) override;

  int steps_per_environment() const { return steps_; }
  VectorEnvironment& environments() { return envs_; }

 private:
  VectorEnvironment& envs_;
  int steps_;
  std::uint64_t seed_;
  bool explore_;
};

/// The seed of episode `episode`'s action noise in RunEpisodes(..., seed, explore):
/// DeriveSeed({seed, episode, 2^63}). A LearnedPolicy whose generator is seeded with it
/// draws the same actions.
inline std::uint64_t EpisodeNoiseSeed(std::uint64_t seed, std::uint64_t episode) {
  return DeriveSeed({seed, episode, 1ULL << 63});
}

/// Runs `num_episodes` whole episodes on `environments` acting with `model` (sampled
/// if `explore`, else the mean), in waves of one episode per environment; episode e
/// resets with DeriveSeed({seed, e}) and draws its noise from DeriveSeed({seed, e,
/// 2^63}). Returns them in episode order (independent of the thread count and of the
/// number of environments).
/// `on_end(e, env)`, if set, is called on the calling thread when episode e has
/// ended, before its environment is reset again (e.g. to take its trajectory log).
std::vector<EpisodeRecord> RunEpisodes(ActorCritic& model, VectorEnvironment& environments, int num_episodes,
                                       std::uint64_t seed, bool explore,
                                       const std::function<void(int, const Environment&)>& on_end = {});

}  // namespace safedock::rl
