#include "safedock/systems/control/policy.h"

#include <stdexcept>
#include <string>

namespace safedock {

void Policy::CheckSizes(const char* who, Eigen::Index observation, Eigen::Index action) const {
  if (observation != observation_size() || action != action_size()) {
    throw std::invalid_argument(std::string(who) + "::Act: got an observation of size " + std::to_string(observation) +
                                " and an action of size " + std::to_string(action) + ", expected " +
                                std::to_string(observation_size()) + " and " + std::to_string(action_size()));
  }
}

}  // namespace safedock
