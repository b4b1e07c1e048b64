#include "safedock/learning/rl/gae.h"

#include <stdexcept>
#include <string>

namespace safedock::rl {

GaeResult ComputeGae(const std::vector<Transition>& batch, double gamma, double lambda) {
  if (!(gamma >= 0.0 && gamma <= 1.0)) throw std::invalid_argument("ComputeGae: gamma = " + std::to_string(gamma) + ", expected [0, 1]");
  if (!(lambda >= 0.0 && lambda <= 1.0)) {
    throw std::invalid_argument("ComputeGae: lambda = " + std::to_string(lambda) + ", expected [0, 1]");
  }
  if (!batch.empty() && !batch.back().terminated && !batch.back().truncated) {
    throw std::invalid_argument("ComputeGae: the last transition neither terminates nor is truncated");
  }
  GaeResult r;
  r.advantages.resize(batch.size());
  r.returns.resize(batch.size());
  double next_advantage = 0.0;
  for (size_t i = batch.size(); i-- > 0;) {
    const Transition& x = batch[i];
    const double bootstrap = x.terminated ? 0.0 : x.next_value;
    const double delta = x.reward + gamma * bootstrap - x.value;
    const bool end = x.terminated || x.truncated;
    const double advantage = delta + (end ? 0.0 : gamma * lambda * next_advantage);
    r.advantages[i] = advantage;
    r.returns[i] = advantage + x.value;
    next_advantage = advantage;
  }
  return r;
}

}  // namespace safedock::rl
