#include "safedock/systems/control/zero_policy.h"

#include <stdexcept>
#include <string>

namespace safedock {

ZeroPolicy::ZeroPolicy(int observation_size, int action_size)
    : observation_size_(observation_size), action_size_(action_size) {
  if (observation_size < 0 || action_size < 0) {
    throw std::invalid_argument("ZeroPolicy: sizes must be >= 0, got observation_size " +
                                std::to_string(observation_size) + " and action_size " + std::to_string(action_size));
  }
}

void ZeroPolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64&,
                     Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("ZeroPolicy", observation.size(), action.size());
  action.setZero();
}

}  // namespace safedock
