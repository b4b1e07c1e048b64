#pragma once
/// @file
/// ZeroOrderHold: samples its input periodically and holds it.

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Samples input "u" at t = offset + k * period (a discrete update) and outputs the
/// last sample as "y" (zero before the first sample). Breaks algebraic loops.
class ZeroOrderHold final : public LeafSystem {
 public:
  /// A hold of `size` elements sampling every `period` seconds from `offset`.
  ZeroOrderHold(double period, int size, double offset = 0.0, std::string name = "");
  /// Sampling period, seconds.
  double period() const { return period_; }

 private:
  double period_;
};

}  // namespace safedock
