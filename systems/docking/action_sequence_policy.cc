#include "safedock/systems/docking/action_sequence_policy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "safedock/common/format.h"

namespace safedock {

ActionSequencePolicy::ActionSequencePolicy(Eigen::MatrixXd actions, double period, double horizon)
    : actions_(std::move(actions)), period_(period), horizon_(horizon) {
  if (actions_.rows() != 9 || actions_.cols() < 1) {
    throw std::invalid_argument("ActionSequencePolicy: the actions are " + std::to_string(actions_.rows()) + " x " +
                                std::to_string(actions_.cols()) + ", expected 9 x K with K >= 1");
  }
  if (!actions_.allFinite()) throw std::invalid_argument("ActionSequencePolicy: an action is not finite");
  if (!(std::isfinite(period) && period > 0.0 && std::isfinite(horizon) && horizon > 0.0)) {
    throw std::invalid_argument("ActionSequencePolicy: period = " + FormatDouble(period) + " s, horizon = " +
                                FormatDouble(horizon) + " s, expected both > 0");
  }
}

void ActionSequencePolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64&,
                               Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("ActionSequencePolicy::Act", observation.size(), action.size());
  const double k = std::round(observation[36] * horizon_ / period_);
  const auto last = static_cast<double>(actions_.cols() - 1);
  action = actions_.col(static_cast<Eigen::Index>(std::clamp(k, 0.0, last)));
}

}  // namespace safedock
