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
/// e1 / (1 - |e1|^2)| (1 each). With stop_at_exit (the default), a witness
/// "funnel_e1" on 1 - |e1| ends the run where the error leaves the funnel,
/// |e(t)| >= 1/phi(t), with a termination carrying a FunnelExit
/// (FunnelExitTermination); evaluating the outputs outside it (an integrator's trial
/// step) throws a FunnelViolation, which adaptive integrators retry shorter. Without
/// it the monitor only watches: the
/// error may leave and re-enter, e1_norm may exceed 1, and e2_norm (defined inside
/// the funnel only) reads 0 outside it; whoever ends the episode decides from the
/// signals (e.g. the seed's component-wise test at the sampling instants).
class FunnelMonitor final : public LeafSystem {
 public:
  /// A monitor for outputs of size `m` >= 1 and funnel `phi`.
  FunnelMonitor(int m, FunnelFunction phi, std::string name = "funnel_monitor", bool stop_at_exit = true);
  /// The funnel function.
  const FunnelFunction& funnel() const { return phi_; }
  /// Whether an exit stops the run (see the class comment).
  bool stop_at_exit() const { return stop_at_exit_; }

 private:
  void CalcSignals(const Context& context, Eigen::Ref<Eigen::VectorXd> signals) const;
  FunnelFunction phi_;
  bool stop_at_exit_;
  int m_;
  int signals_;
};

}  // namespace safedock
