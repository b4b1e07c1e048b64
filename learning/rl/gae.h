#pragma once
/// @file
/// ComputeGae: generalized advantage estimation over a batch of transitions.

#include <vector>

namespace safedock::rl {

/// One transition s_t -a_t-> s_{t+1} of a rollout, in time order within an episode.
struct Transition {
  double reward = 0.0;      ///< r_t
  double value = 0.0;       ///< V(s_t), the critic's estimate
  double next_value = 0.0;  ///< V(s_{t+1}); ignored if terminated
  bool terminated = false;  ///< s_{t+1} is terminal: no value beyond it
  bool truncated = false;   ///< the episode was cut at s_{t+1} (time limit): bootstrap from next_value
};

/// Advantages and value targets of one batch.
struct GaeResult {
  std::vector<double> advantages;  ///< A_t
  std::vector<double> returns;     ///< value targets R_t = A_t + V(s_t)
};

/// GAE(gamma, lambda) (Schulman et al. 2016): with
///   delta_t = r_t + gamma (1 - terminated_t) V(s_{t+1}) - V(s_t),
///   A_t = delta_t + gamma lambda (1 - end_t) A_{t+1},   end_t = terminated_t or truncated_t,
/// computed backwards. The batch may hold several episodes back to back; the last
/// transition must end its episode or be truncated (a rollout cut mid-episode is a
/// truncation: set truncated and next_value). Throws std::invalid_argument for gamma
/// or lambda outside [0, 1] or a last transition that neither ends nor is truncated.
GaeResult ComputeGae(const std::vector<Transition>& batch, double gamma, double lambda);

}  // namespace safedock::rl
