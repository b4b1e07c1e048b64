#pragma once
/// @file
/// ZooPendulumConfig and RunPendulumValidation: PPO on Pendulum-v1 against
/// rl-baselines3-zoo's published result.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "safedock/learning/rl/ppo_trainer.h"

namespace safedock::rl {

/// rl-baselines3-zoo's PPO settings for Pendulum-v1 in our terms (run them on 4
/// environments x 1024 steps per iteration): gamma 0.9, GAE lambda 0.95, lr 1e-3,
/// 10 epochs, clip 0.2, [64, 64] tanh; our choices where the zoo differs or has no
/// counterpart: 256-sample minibatches, no KL penalty (kl_coeff 0), no value-loss
/// cap (vf_clip 1e9: returns reach -160, RLlib's cap of 10 would freeze the critic),
/// gradient-norm clip 0.5, a state-dependent log-std instead of gSDE.
PpoTrainerConfig ZooPendulumConfig(std::uint64_t seed);

/// One point of the validation's learning curve.
struct PendulumCurvePoint {
  int iteration = 0;  ///< iterations trained (0: before training)
  long steps = 0;     ///< environment steps trained
  double train_return = std::numeric_limits<double>::quiet_NaN();  ///< the iteration's training episodes (NaN at 0)
  bool evaluated = false;  ///< whether the greedy evaluation ran at this point
  double eval_mean = std::numeric_limits<double>::quiet_NaN();  ///< 100 greedy episodes' mean return
  double eval_sd = std::numeric_limits<double>::quiet_NaN();    ///< and their standard deviation
  double final_kl = 0.0;           ///< the update's KL divergence at its end
  double steps_per_second = 0.0;   ///< training steps per wall-clock second so far
};

/// Trains PPO (ZooPendulumConfig(seed)) on Pendulum-v1 for ceil(steps / 4096)
/// iterations of 4 environments x 1024 steps on `threads` threads, with a greedy
/// evaluation of 100 episodes (seed + 1000) before training, every 5 iterations and
/// after the last. Calls `on_point` with each point as it is made; returns them all.
/// The results do not depend on `threads`.
std::vector<PendulumCurvePoint> RunPendulumValidation(std::uint64_t seed, long steps, int threads,
                                                      const std::function<void(const PendulumCurvePoint&)>& on_point);

/// Writes DIR/pendulum_curve.png with gnuplot from DIR/pendulum_curve.csv (columns
/// iteration, steps, train_return, eval_return_mean, eval_return_std), with the
/// published result (rl-baselines3-zoo: -172 +- 104). Throws std::runtime_error if
/// gnuplot fails.
void WritePendulumCurveFigure(const std::string& dir);

}  // namespace safedock::rl
