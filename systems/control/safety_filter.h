#pragma once
/// @file
/// SafetyFilter: blends the funnel controller's input with the learned policy's.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// The guarded control input u = alpha * u_funnel + u_rl (units of the plant input).
///
/// With `funnel_enabled` (the default): inputs "alpha" (1, dimensionless weight of
/// the funnel controller), "u_funnel" (m) and "u_rl" (m), in that order. Without it
/// (pure learning): one input "u_rl" (m) and u = u_rl. Output "u" (m) depends
/// directly on every input. No state.
class SafetyFilter final : public LeafSystem {
 public:
  /// A filter for inputs of size `m` >= 1.
  explicit SafetyFilter(int m, bool funnel_enabled = true, std::string name = "safety_filter");

  /// Input size m.
  int size() const { return m_; }
  /// Whether the funnel controller's input is blended in.
  bool funnel_enabled() const { return funnel_enabled_; }

 private:
  int m_;
  bool funnel_enabled_;
};

}  // namespace safedock
