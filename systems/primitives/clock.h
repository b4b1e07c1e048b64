#pragma once
/// @file
/// Clock: outputs the simulation time, scaled.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// No inputs; output "time" (1) = scale * t, t the context's time in seconds (scale
/// 1: seconds; scale 1/T: the fraction t/T of an episode of T seconds). No state.
class Clock final : public LeafSystem {
 public:
  /// A clock multiplying the time by `scale` (finite; throws std::invalid_argument
  /// otherwise).
  explicit Clock(double scale = 1.0, std::string name = "clock");

  /// The factor applied to the time.
  double scale() const { return scale_; }
  /// Output "time".
  const OutputPort& get_time_output_port() const { return get_output_port(0); }

 private:
  double scale_;
};

}  // namespace safedock
