#pragma once
/// @file
/// ZeroPolicy: the policy whose action is always zero.

#include "safedock/systems/control/policy.h"

namespace safedock {

/// Acts with the zero action whatever the observation; draws nothing from the
/// generator. A baseline (funnel control alone) and a test double.
class ZeroPolicy final : public Policy {
 public:
  /// A policy for observations of `observation_size` and actions of `action_size`
  /// elements (both >= 0).
  ZeroPolicy(int observation_size, int action_size);

  /// Number of elements of an observation.
  int observation_size() const override { return observation_size_; }
  /// Number of elements of an action.
  int action_size() const override { return action_size_; }
  /// Writes zeros into `action`.
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;

 private:
  int observation_size_;
  int action_size_;
};

}  // namespace safedock
