#pragma once
/// @file
/// Simulator: advances a System's Context in time, with events and witnesses.

#include <functional>
#include <memory>
#include <stdexcept>

#include "safedock/diagrams/simulator_config.h"
#include "safedock/diagrams/simulator_status.h"
#include "safedock/systems/framework/context.h"
#include "safedock/systems/framework/system.h"

namespace safedock {

/// The integration method gave up (a step below min_step, a SUNDIALS failure): the
/// message names the system, the method and its verdict. Errors thrown by blocks
/// pass through the Simulator with their own types instead.
class IntegrationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Counts of what the Simulator did, accumulated since Initialize().
struct SimulatorStatistics {
  long steps = 0;                   ///< accepted integration steps
  long rejected_steps = 0;          ///< steps the method rejected (error test or convergence)
  long derivative_evaluations = 0;  ///< calls of the system's CalcTimeDerivatives
  long jacobian_evaluations = 0;    ///< Jacobian estimates (CVODE BDF)
  long discrete_updates = 0;        ///< periodic discrete update events handled
  long unrestricted_updates = 0;    ///< periodic unrestricted update events handled
  long publishes = 0;               ///< publish events handled (periodic and per step)
  long witness_triggers = 0;        ///< witness functions whose handler ran
  long integrator_restarts = 0;     ///< restarts after events
  /// All events that changed state: updates plus witness triggers.
  long events() const { return discrete_updates + unrestricted_updates + witness_triggers; }
};

/// Advances a System through time. Periodic updates fire exactly at their times (the
/// integrator stops there and restarts); periodic publishes fire exactly at their
/// times too, on the method's dense-output state there, without stopping it (a
/// publish due where the integrator stops fires there, after the updates); witness
/// crossings are located by the method's root finding and handled there. A witness
/// handler may end the simulation by returning EventStatus::ReachedTermination():
/// AdvanceTo() then returns a termination status, which is a value, not an
/// exception. Failures of the method throw IntegrationFailure (a std::runtime_error)
/// naming the system, the time and, for SUNDIALS, the flag. One Simulator per thread; many may share one System,
/// each with its own Context.
class Simulator {
 public:
  /// Simulates `system` (which must outlive the Simulator) in `context` (a default
  /// context if null) with `config`.
  explicit Simulator(const System& system, std::unique_ptr<Context> context = nullptr,
                     SimulatorConfig config = {});
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  ~Simulator();

  /// Prepares the integrator at the context's time and publishes the initial state.
  /// Call again after replacing the context's state to start over.
  void Initialize();
  /// Advances to time `t_final` (seconds, not before the current time), handling every
  /// event due in [now, t_final], those at t_final included: afterwards the context
  /// holds the state just after t_final's events, and the status says
  /// kReachedTime with time t_final.
  ///
  /// If a witness handler requests termination, the simulation stops at the located
  /// crossing instead and returns kTerminated with that time: the handlers of the
  /// witnesses that crossed there run in the order of the leaves and their
  /// declarations up to the first that requests termination (later ones do not run),
  /// and the context holds the time and state at the crossing as they left it. Neither the
  /// per-step publishes nor the monitor run at that point, and the periodic events
  /// due at that time are not handled yet. A further AdvanceTo() continues from
  /// there (the integrator restarts from the context; the witness that terminated
  /// triggers again only at a new crossing). An exception thrown by a handler is an
  /// error and propagates unchanged.
  SimulatorStatus AdvanceTo(double t_final);
  /// As AdvanceTo(), but where AdvanceTo() would throw an IntegrationFailure or a
  /// block's RecoverableEvaluationError (the method could not go on, or could not
  /// recover from a trial point outside a block's domain), returns a kFailed status
  /// instead: its message is the error's, its payload the error's payload (if any),
  /// its time the context's, which holds the last state the Simulator reached. A
  /// caller that knows where the simulated system's domain ends (a funnel's
  /// singular boundary) reads that as a value; every other exception propagates.
  SimulatorStatus TryAdvanceTo(double t_final);

  /// The context being simulated.
  const Context& get_context() const;
  /// The context, writable (changes are picked up by the next AdvanceTo()).
  Context& get_mutable_context();
  /// Calls `monitor` after Initialize() and after every accepted step.
  void set_monitor(std::function<void(const Context&)> monitor);
  /// What happened since Initialize().
  SimulatorStatistics get_statistics() const;
  /// The configuration in use.
  const SimulatorConfig& get_config() const;
  /// The integration method's name, e.g. "CVODE BDF".
  std::string get_integrator_name() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace safedock
