#pragma once
/// @file
/// TrajectorySource: a block that outputs a Trajectory and its derivatives.

#include <memory>
#include <string>

#include "safedock/common/trajectories/trajectory.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Outputs y(t), y'(t) and y''(t) of a Trajectory at the context's time on ports
/// "y_ref", "y_ref_dot" and "y_ref_ddot" (each of the trajectory's size; units those
/// of the trajectory per second^0, ^1, ^2). No inputs; the outputs depend on time
/// only. The three are computed by one Trajectory::Evaluate() call per time, held in
/// one cache entry.
class TrajectorySource final : public LeafSystem {
 public:
  /// A source of `trajectory` (not null; shared, never modified).
  explicit TrajectorySource(std::shared_ptr<const Trajectory> trajectory, std::string name = "trajectory_source");

  /// The trajectory.
  const Trajectory& trajectory() const { return *trajectory_; }
  /// Output "y_ref".
  const OutputPort& get_value_output_port() const { return get_output_port(0); }
  /// Output "y_ref_dot".
  const OutputPort& get_first_derivative_output_port() const { return get_output_port(1); }
  /// Output "y_ref_ddot".
  const OutputPort& get_second_derivative_output_port() const { return get_output_port(2); }

 private:
  std::shared_ptr<const Trajectory> trajectory_;
  int n_ = 0;
  int cache_ = -1;
};

}  // namespace safedock
