#pragma once
/// @file
/// GreedyAdversaryPolicy: the bounded action that pushes |e2| outward fastest.

#include <Eigen/Core>

#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/policy.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// A worst-case learner for verification: at each sample it takes the action in the
/// box [lower, upper] that maximises d/dt |e2|^2 given the current state, the funnel
/// controller's transformed error e2 = phi e_dot + e1 / (1 - |e1|^2), e1 = phi e
/// (docs/control.md). The input enters y_ddot = a(q, q_dot) + G(q) u affinely, so
///   d/dt |e2|^2 = c(x, t) + 2 phi e2^T G(q) u,
/// and the maximiser is bang-bang: a_i = upper_i where (G^T e2)_i >= 0, else lower_i.
/// G is the nominal model's (the seed's parameters unless given), whatever the plant
/// runs. Where |e1| >= 1 (e2 undefined) it pushes |e1| outward instead (e2 := e).
///
/// Observes the docking loop's full observation (37: state, e, e_dot, t/T,
/// DockingObservation::kFull); acts 9. Deterministic; ignores the generator.
class GreedyAdversaryPolicy final : public Policy {
 public:
  /// For the funnel `funnel`, episodes of `horizon` > 0 seconds (to read t from t/T) and
  /// the action box [lower, upper] (9 each, finite, lower <= upper). Throws
  /// std::invalid_argument otherwise.
  GreedyAdversaryPolicy(FunnelFunction funnel, double horizon, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const SatelliteParameters& model = SatelliteParameters{});

  int observation_size() const override { return 37; }
  int action_size() const override { return 9; }
  /// The greedy action for `observation` (37).
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;

 private:
  FunnelFunction funnel_;
  double horizon_;
  Vector9d lower_, upper_;
  SatelliteDynamics model_;
};

}  // namespace safedock
