#include "safedock/common/random_numbers.h"
#include "safedock/systems/control/uniform_random_policy.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace safedock {

UniformRandomPolicy::UniformRandomPolicy(int observation_size, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper)
    : observation_size_(observation_size), lower_(lower), upper_(upper) {
  if (observation_size < 0) {
    throw std::invalid_argument("UniformRandomPolicy: observation_size must be >= 0, got " +
                                std::to_string(observation_size));
  }
  if (lower.size() != upper.size()) {
    throw std::invalid_argument("UniformRandomPolicy: lower has size " + std::to_string(lower.size()) +
                                " but upper has size " + std::to_string(upper.size()));
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] <= upper[i])) {
      throw std::invalid_argument("UniformRandomPolicy: need finite lower[i] <= upper[i]; at i = " + std::to_string(i) +
                                  " lower = " + std::to_string(lower[i]) + ", upper = " + std::to_string(upper[i]));
    }
  }
}

void UniformRandomPolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
                              Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("UniformRandomPolicy", observation.size(), action.size());
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    action[i] = lower_[i] + UniformUnit(rng) * (upper_[i] - lower_[i]);
  }
}

}  // namespace safedock
