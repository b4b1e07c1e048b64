#pragma once
/// @file
/// Environment: the episodic interface a learner sees (reset with a seed, step with an action).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace safedock::rl {

/// What one Step did.
struct StepResult {
  double reward = 0.0;      ///< r_k for the step just taken
  bool terminated = false;  ///< the new state is terminal: no value beyond it
  bool truncated = false;   ///< the episode was cut (time limit); the new state is not terminal
  /// Whether the episode is over (a new one needs Reset).
  bool done() const { return terminated || truncated; }
};

/// Named numbers an environment reports about a finished episode (e.g. "violated",
/// "interventions"); the learner averages and logs them.
using EpisodeMetrics = std::vector<std::pair<std::string, double>>;

/// An episodic environment with a continuous action space normalised to [-1, 1]^d:
/// Step clips every action component to [-1, 1] and maps it affinely onto the
/// environment's own bounds. An instance holds one episode's state; independent
/// instances may be stepped on different threads at the same time.
class Environment {
 public:
  virtual ~Environment() = default;
  /// Size of the observation vector.
  virtual int observation_size() const = 0;
  /// Size of the (normalised) action vector.
  virtual int action_size() const = 0;
  /// Starts an episode whose random initial conditions (if any) come from `seed`, and
  /// writes its first observation (observation_size() entries).
  virtual void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) = 0;
  /// Applies `action` (action_size() entries, clipped to [-1, 1]) for one step and
  /// writes the observation after it. Throws std::logic_error if the episode is over
  /// or was never reset.
  virtual StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation) = 0;
  /// Metrics of the episode so far (complete once Step reported done()). Default: none.
  virtual EpisodeMetrics GetEpisodeMetrics() const { return {}; }
};

}  // namespace safedock::rl
