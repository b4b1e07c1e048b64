#pragma once
/// @file
/// FunnelBlend: adds the weighted funnel controller's input to the learned policy's.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// The funnel filters' last block: u = alpha * u_funnel + u_rl (units of the plant
/// input). Inputs "alpha" (1, the dimensionless weight of the funnel controller, e.g.
/// DwellTimeActivation's), "u_funnel" (m) and "u_rl" (m), in that order. Outputs "u"
/// (m), "correction" = alpha * u_funnel (m, what the funnel added),
/// "intervention_rate" = alpha |u_funnel - u_rl| (1, the paper's intervention cost per
/// second) and "correction_norm" = |alpha u_funnel| (1); each depends directly on the
/// inputs it reads. No state.
class FunnelBlend final : public LeafSystem {
 public:
  /// A blend for inputs of size `m` >= 1.
  explicit FunnelBlend(int m, std::string name = "funnel_blend");

  /// Input size m.
  int size() const { return m_; }

 private:
  int m_;
};

}  // namespace safedock
