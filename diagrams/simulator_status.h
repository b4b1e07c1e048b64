#pragma once
/// @file
/// SimulatorStatus: what Simulator::AdvanceTo() reached, the requested time or a
/// termination requested by an event handler.

#include <exception>
#include <memory>
#include <string>

#include "safedock/systems/framework/abstract_value.h"

namespace safedock {

/// What one Simulator::AdvanceTo() call reached. Either the requested final time, or
/// a termination that an event handler requested by returning
/// EventStatus::ReachedTermination(): then the fields say when, who, which event and
/// why, and the handler's typed payload (if any) is available without parsing the
/// message. A reached-time status holds no strings and never allocates.
struct SimulatorStatus {
  /// Why AdvanceTo() returned.
  enum class Reason {
    kReachedTime,  ///< the requested final time was reached
    kTerminated,   ///< an event handler ended the simulation early
    /// Simulator::TryAdvanceTo() only: the method gave up, or a block's
    /// RecoverableEvaluationError could not be recovered from; `message` says why,
    /// `system_path` names the simulated system (or the block, if it said), and
    /// `payload` is the block's error payload (e.g. a FunnelExit), if any.
    kFailed,
  };

  Reason reason = Reason::kReachedTime;
  double time = 0.0;        ///< the context's time on return [s]: t_final or the termination's
  std::string system_path;  ///< pathname of the system that requested termination, e.g. "loop/funnel_monitor"
  std::string event_name;   ///< the event that did, e.g. a witness's name "funnel_e1"
  std::string message;      ///< the handler's human-readable reason, e.g. "|e1| = 1.0000 >= 1"
  std::shared_ptr<const AbstractValue> payload;  ///< the handler's typed payload (null if none)
  /// kFailed: the error TryAdvanceTo() caught (rethrow it to treat it as one).
  std::exception_ptr error;
  /// kFailed: true if the integration method gave up (an IntegrationFailure), false
  /// if a block's RecoverableEvaluationError could not be recovered from.
  bool method_failed = false;

  /// Whether the requested final time was reached.
  bool reached_time() const { return reason == Reason::kReachedTime; }
  /// Whether an event handler ended the simulation.
  bool terminated() const { return reason == Reason::kTerminated; }
  /// Whether TryAdvanceTo() stopped at a failure.
  bool failed() const { return reason == Reason::kFailed; }
  /// The termination's payload if it is a T, else null (e.g. a FunnelExit).
  template <class T>
  const T* maybe_get_payload() const {
    return payload ? payload->maybe_get_value<T>() : nullptr;
  }
};

/// One line for `status`: "reached t = 60 s", "terminated at t = 12.3 s by
/// 'loop/funnel_monitor' (funnel_e1): |e1| = 1.0000 >= 1", or "failed at t = 3.2 s:
/// MESSAGE" (10 significant digits).
std::string FormatSimulatorStatus(const SimulatorStatus& status);

}  // namespace safedock
