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
  /// In a VectorRolloutCollector's rollout: the environment it ran in (its index among
  /// all environments of the run, `first_environment` included) and the collection
  /// step (0-based) at which it ended; -1 from RunEpisodes.
  int environment = -1;
  int end_step = -1;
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
/// on the thread count. The episodes are listed in the order they ended (by step, then
/// by environment).
///
/// A collector can hold a contiguous share of a larger run's environments (one process
/// of several, see ShardedRolloutCollector): its environment e is then environment
/// i = first_environment + e of the run, and uses that i in its seeds, so the shares'
/// samples are exactly those of one collector over all environments.
class VectorRolloutCollector final : public RolloutCollector {
 public:
  /// Over `environments` (must outlive the collector), which are the run's environments
  /// first_environment, first_environment + 1, ... (>= 0).
  VectorRolloutCollector(VectorEnvironment& environments, int steps_per_environment, std::uint64_t seed,
                         bool explore = true, int first_environment = 0);
  void Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) override;

  int steps_per_environment() const { return steps_; }
  /// The run's index of this collector's first environment.
  int first_environment() const { return first_; }
  VectorEnvironment& environments() { return envs_; }

 private:
  VectorEnvironment& envs_;
  int steps_;
  std::uint64_t seed_;
  bool explore_;
  int first_;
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

/// As above for the episodes numbered `episodes` only (each >= 0; e.g. one process's
/// share of an evaluation): episode e resets and draws its noise as episode e of the
/// overload above, so its record is the same. Returns them in the order of `episodes`;
/// `on_end(e, env)` receives the episode's number e.
std::vector<EpisodeRecord> RunEpisodes(ActorCritic& model, VectorEnvironment& environments,
                                       const std::vector<int>& episodes, std::uint64_t seed, bool explore,
                                       const std::function<void(int, const Environment&)>& on_end = {});

}  // namespace safedock::rl
