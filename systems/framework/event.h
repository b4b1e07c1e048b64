#pragma once
/// @file
/// Event declarations of a LeafSystem: periodic discrete updates, periodic
/// unrestricted updates, publish events and witness functions.

#include <functional>
#include <string>

#include <Eigen/Core>

#include "safedock/systems/framework/event_status.h"

namespace safedock {

class Context;

/// Computes a leaf's next discrete state. `next` arrives holding the current discrete
/// state; the handler overwrites what changes. Must not depend on other handlers.
using DiscreteUpdateHandler = std::function<void(const Context&, Eigen::Ref<Eigen::VectorXd> next)>;
/// Changes anything in a leaf's context (continuous, discrete and abstract state).
using UnrestrictedUpdateHandler = std::function<void(Context*)>;
/// Observes a context without changing its state (may write its scratch storage).
using PublishHandler = std::function<void(const Context&)>;
/// Handles a witness crossing: may change anything in a leaf's context, and may ask
/// to end the simulation there by returning EventStatus::ReachedTermination().
using WitnessHandler = std::function<EventStatus(Context*)>;
/// A guard function: a witness triggers when its value changes sign.
using WitnessGuard = std::function<double(const Context&)>;

/// Times t_k = offset + k * period, k = 0, 1, ... (seconds).
struct PeriodicTiming {
  double period = 0.0;  ///< seconds, > 0
  double offset = 0.0;  ///< seconds, >= 0
};

/// A periodic discrete update: xd <- handler(context) at each of `timing`'s times.
struct PeriodicDiscreteUpdateEvent {
  PeriodicTiming timing;
  DiscreteUpdateHandler handler;
};

/// A periodic unrestricted update: may change any state at each of `timing`'s times.
struct PeriodicUnrestrictedUpdateEvent {
  PeriodicTiming timing;
  UnrestrictedUpdateHandler handler;
};

/// A publish event: periodic (`per_step` false) or after every accepted step and at
/// initialisation (`per_step` true).
struct PublishEvent {
  bool per_step = false;
  PeriodicTiming timing;
  PublishHandler handler;
};

/// Which sign changes of a witness guard trigger its handler.
enum class WitnessDirection {
  kPositiveToNegative,  ///< guard falls through zero
  kNegativeToPositive,  ///< guard rises through zero
  kCrossesZero,         ///< either
};

/// A witness function: the simulator locates the time at which `guard` changes sign
/// (in `direction`) and then calls `handler` (if any) on the context at that time.
/// A handler returning EventStatus::ReachedTermination() ends the simulation there.
struct WitnessFunction {
  std::string name;  ///< the event's name, reported in a SimulatorStatus
  WitnessDirection direction = WitnessDirection::kCrossesZero;
  WitnessGuard guard;
  WitnessHandler handler;
};

}  // namespace safedock
