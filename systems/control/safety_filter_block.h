#pragma once
/// @file
/// SafetyFilterBlock: runs any SafetyFilter as a block of a diagram.

#include <memory>
#include <string>

#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Adapts a SafetyFilter to the ports every filter of the docking loop has.
///
/// Inputs, in this order: "state" (n), "y", "y_dot", "y_ref", "y_ref_dot",
/// "y_ref_ddot" (p each) and "u_rl" (m). Outputs: "u" (m, the applied input),
/// "correction" = u - u_rl (m), "activity" (1, the filter's return value) and
/// "intervention_rate" = |u - u_rl| (1, Euclidean; what the learner is charged per
/// second). Every output depends directly on every input. The filter's result is
/// cached per context change, so the four outputs cost one Filter() call. No state.
class SafetyFilterBlock final : public LeafSystem {
 public:
  /// Runs `filter` (not null; shared, never modified). Throws std::invalid_argument
  /// for a null filter or sizes below 1.
  explicit SafetyFilterBlock(std::shared_ptr<const SafetyFilter> filter, std::string name = "safety_filter");

  /// The filter.
  const SafetyFilter& filter() const { return *filter_; }

 private:
  void CalcFiltered(const Context& context, Eigen::Ref<Eigen::VectorXd> out) const;

  std::shared_ptr<const SafetyFilter> filter_;
  int m_;
  int filtered_ = -1;  // cache: (u, activity)
};

}  // namespace safedock
