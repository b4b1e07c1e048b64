#pragma once
/// @file
/// FunnelMonitor: watches the tracking error against the funnel without controlling.

#include <string>

#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// The funnel's bookkeeping without its control law, for runs with the funnel
/// controller switched off: inputs "y", "y_dot", "y_ref", "y_ref_dot" (m each);
/// outputs "e" = y - y_ref (m), "e1_norm" = phi |e| and "e2_norm" = |phi e_dot +
/// e1 / (1 - |e1|^2)| (1 each). A witness on 1 - |e1| stops the run where the error
/// leaves the funnel, |e(t)| >= 1/phi(t), with a FunnelViolation; evaluating outside
/// it (an integrator's trial step) throws one too, which adaptive integrators retry.
class FunnelMonitor final : public LeafSystem {
 public:
  /// A monitor for outputs of size `m` >= 1 and funnel `phi`.
  FunnelMonitor(int m, FunnelFunction phi, std::string name = "funnel_monitor");
  /// The funnel function.
  const FunnelFunction& funnel() const { return phi_; }

 private:
  void CalcSignals(const Context& context, Eigen::Ref<Eigen::VectorXd> signals) const;
  FunnelFunction phi_;
  int m_;
  int signals_;
};

}  // namespace safedock
