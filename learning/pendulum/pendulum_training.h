#pragma once
/// @file
/// ZooPendulumConfig: the PPO settings of the Pendulum-v1 validation.

#include <cstdint>

#include "safedock/learning/rl/ppo_trainer.h"

namespace safedock::rl {

/// rl-baselines3-zoo's PPO settings for Pendulum-v1 in our terms (run them on 4
/// environments x 1024 steps per iteration): gamma 0.9, GAE lambda 0.95, lr 1e-3,
/// 10 epochs, clip 0.2, [64, 64] tanh; our choices where the zoo differs or has no
/// counterpart: 256-sample minibatches, no KL penalty (kl_coeff 0), no value-loss
/// cap (vf_clip 1e9: returns reach -160, RLlib's cap of 10 would freeze the critic),
/// gradient-norm clip 0.5, a state-dependent log-std instead of gSDE.
PpoTrainerConfig ZooPendulumConfig(std::uint64_t seed);

}  // namespace safedock::rl
