#pragma once
/// @file
/// ActionSequencePolicy: a fixed, time-indexed sequence of actions (open loop).

#include <Eigen/Core>

#include "safedock/systems/control/policy.h"

namespace safedock {

/// Plays actions a_0, a_1, ... (the columns of a 9 x K matrix) at the sampling instants
/// t_k = k * period: at the sample where the observation's t/T gives t, it acts
/// a_k, k = round(t / period) clamped to [0, K-1]. A search-based adversary optimises
/// such sequences. Observes the docking loop's full observation (37, the last entry
/// t/T, DockingObservation::kFull); acts 9. Deterministic; ignores the generator.
class ActionSequencePolicy final : public Policy {
 public:
  /// `actions` (9 x K, K >= 1, finite), the sampling `period` > 0 [s] and the episode's
  /// `horizon` > 0 [s]. Throws std::invalid_argument otherwise.
  ActionSequencePolicy(Eigen::MatrixXd actions, double period, double horizon);

  int observation_size() const override { return 37; }
  int action_size() const override { return 9; }
  /// The sequence's action for the sample at the observation's time.
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;
  /// The actions, one column per sample.
  const Eigen::MatrixXd& actions() const { return actions_; }

 private:
  Eigen::MatrixXd actions_;
  double period_;
  double horizon_;
};

}  // namespace safedock
