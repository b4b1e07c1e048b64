#include "safedock/systems/docking/greedy_adversary_policy.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "safedock/common/format.h"

namespace safedock {

GreedyAdversaryPolicy::GreedyAdversaryPolicy(FunnelFunction funnel, double horizon, const Eigen::VectorXd& lower,
                                             const Eigen::VectorXd& upper, const SatelliteParameters& model)
    : funnel_(std::move(funnel)), horizon_(horizon), model_(model) {
  if (!(std::isfinite(horizon) && horizon > 0.0)) {
    throw std::invalid_argument("GreedyAdversaryPolicy: horizon = " + FormatDouble(horizon) + " s, expected > 0");
  }
  if (lower.size() != 9 || upper.size() != 9) {
    throw std::invalid_argument("GreedyAdversaryPolicy: the action bounds have sizes " + std::to_string(lower.size()) +
                                " and " + std::to_string(upper.size()) + ", expected 9");
  }
  for (int i = 0; i < 9; ++i) {
    if (!(std::isfinite(lower[i]) && std::isfinite(upper[i]) && lower[i] <= upper[i])) {
      throw std::invalid_argument("GreedyAdversaryPolicy: bounds [" + FormatDouble(lower[i]) + ", " +
                                  FormatDouble(upper[i]) + "] of action " + std::to_string(i) +
                                  ", expected finite lower <= upper");
    }
  }
  lower_ = lower;
  upper_ = upper;
}

void GreedyAdversaryPolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64&,
                                Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("GreedyAdversaryPolicy::Act", observation.size(), action.size());
  const double t = observation[36] * horizon_;
  const double phi = funnel_.phi(t);
  const Vector9d q = observation.head<9>();
  const Vector9d e = observation.segment<9>(18);
  const Vector9d e_dot = observation.segment<9>(27);
  const Vector9d e1 = phi * e;
  const double e1_sq = e1.squaredNorm();
  const Vector9d e2 = e1_sq < 1.0 ? Vector9d(phi * e_dot + e1 / (1.0 - e1_sq)) : e;
  const Vector9d gradient = model_.InputMatrix(q).transpose() * e2;  // d/du of (d/dt |e2|^2) / (2 phi)
  for (int i = 0; i < 9; ++i) action[i] = gradient[i] >= 0.0 ? upper_[i] : lower_[i];
}

}  // namespace safedock
