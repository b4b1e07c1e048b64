#pragma once
/// @file
/// EventStatus: what an event handler reports back to the Simulator.

#include <memory>
#include <string>
#include <utility>

#include "safedock/systems/framework/abstract_value.h"

namespace safedock {

class System;

/// What an event handler did. Errors are not a status: a handler that cannot do its
/// job throws. A handler that finds the simulation is over (a goal reached, a safety
/// envelope left) returns ReachedTermination(): the Simulator then stops at the
/// event's time and Simulator::AdvanceTo() returns a SimulatorStatus saying who
/// asked, why, and with what payload. Building a DidNothing() or Succeeded() status
/// never allocates.
class EventStatus {
 public:
  /// What happened, in increasing order of consequence.
  enum class Severity {
    kDidNothing,          ///< the handler had nothing to do
    kSucceeded,           ///< the handler did its job
    kReachedTermination,  ///< the simulation should end at this event's time
  };

  /// The handler had nothing to do.
  static EventStatus DidNothing() { return EventStatus(Severity::kDidNothing); }
  /// The handler did its job (what a handler returning void reports).
  static EventStatus Succeeded() { return EventStatus(Severity::kSucceeded); }
  /// `system` (which must outlive the status; usually the handler's own block) asks
  /// to end the simulation, saying why in `message` (human-readable, e.g.
  /// "|e1| = 1.0000 >= 1").
  static EventStatus ReachedTermination(const System& system, std::string message) {
    EventStatus s(Severity::kReachedTermination);
    s.system_ = &system;
    s.message_ = std::move(message);
    return s;
  }
  /// As above with a typed `payload` (copy-constructible) for the caller of
  /// AdvanceTo(), read back with SimulatorStatus::maybe_get_payload<T>().
  template <class T>
  static EventStatus ReachedTermination(const System& system, std::string message, T payload) {
    EventStatus s = ReachedTermination(system, std::move(message));
    s.payload_ = std::make_shared<const Value<T>>(std::move(payload));
    return s;
  }

  /// What happened.
  Severity severity() const { return severity_; }
  /// Whether the handler asked to end the simulation.
  bool reached_termination() const { return severity_ == Severity::kReachedTermination; }
  /// The system that asked to end the simulation (null otherwise).
  const System* system() const { return system_; }
  /// Why (empty unless reached_termination()).
  const std::string& message() const { return message_; }
  /// The typed payload of a termination (null if none).
  const std::shared_ptr<const AbstractValue>& payload() const { return payload_; }

 private:
  explicit EventStatus(Severity severity) : severity_(severity) {}

  Severity severity_;
  const System* system_ = nullptr;
  std::string message_;
  std::shared_ptr<const AbstractValue> payload_;
};

}  // namespace safedock
