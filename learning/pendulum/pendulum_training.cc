#include "safedock/learning/pendulum/pendulum_training.h"

namespace safedock::rl {

PpoTrainerConfig ZooPendulumConfig(std::uint64_t seed) {
  PpoTrainerConfig c;
  c.gamma = 0.9;
  c.lambda = 0.95;
  c.model.hidden = {64, 64};
  c.update.num_epochs = 10;
  c.update.minibatch_size = 256;
  c.update.learning_rate = 1e-3;
  c.update.loss.clip_param = 0.2;
  c.update.loss.kl_coeff = 0.0;
  c.update.loss.vf_clip_param = 1e9;
  c.update.max_grad_norm = 0.5;
  c.seed = seed;
  return c;
}

}  // namespace safedock::rl
