#pragma once
/// @file
/// FunnelViolation: the exception thrown when a funnel block is evaluated outside
/// its funnel.

#include <stdexcept>
#include <string>
#include <string_view>

#include "safedock/systems/framework/recoverable_evaluation_error.h"

namespace safedock {

/// Thrown by FunnelController (and a stopping FunnelMonitor) asked for its outputs
/// where |e1| >= 1 or |e2| >= 1, outside the funnel, where they are undefined. what()
/// reads e.g. "funnel controller 'loop/funnel_controller' left the funnel at t =
/// 12.3: |e2| = 1.0000 >= 1". Copying never throws. Thrown from an integrator's
/// trial step it is recoverable: the step is retried shorter, so that the block's
/// witness can locate the exact exit, which ends the run as a termination status
/// (FunnelExit), not as this exception. It escapes AdvanceTo() only when the method
/// cannot recover (e.g. a fixed step that crosses the boundary), as an error;
/// Simulator::TryAdvanceTo() returns it as a failed status whose payload is the
/// FunnelExit (with the controller's pathname as its source).
class FunnelViolation : public RecoverableEvaluationError {
 public:
  /// A violation by the controller at `system_path` at `time` (seconds) of the
  /// transformed error `which` ("e1" or "e2"; anything else throws
  /// std::invalid_argument) whose norm is `value` (dimensionless).
  FunnelViolation(const std::string& system_path, double time, std::string_view which, double value);

  /// Simulation time of the violation, seconds.
  double time() const noexcept { return time_; }
  /// Which transformed error left the funnel: "e1" or "e2".
  std::string_view which() const noexcept { return which_; }
  /// Its Euclidean norm |e1| or |e2| (dimensionless; >= 1 up to root-finding
  /// tolerance when reported by a witness).
  double value() const noexcept { return value_; }

 private:
  double time_;
  const char* which_;  // a string literal: keeps copying nothrow
  double value_;
};

}  // namespace safedock
