#pragma once
/// @file
/// MakeDockingDiagram: the seed's guarded control loop as one diagram.

#include <memory>
#include <string>
#include <vector>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"

namespace safedock {

class SatellitePlant;
class TrajectorySource;
class FunnelController;
class FunnelMonitor;
class FunnelFunction;
class DwellTimeActivation;
class SafetyFilter;
class SampledPolicy;
class Policy;
class Trajectory;
class VectorLogSink;
class RunningMaximumSink;

/// The docking loop and typed handles to its blocks (owned by `diagram`).
///
///   reference ─ y_ref, y_ref_dot ─┐
///   plant ─ y, y_dot ─────────────┴─> funnel controller ─ u_funnel ─┐
///                                      └ |e2| ─> activation ─ alpha ─┤
///   plant ─ state ─> sampled policy ─ u_RL ─────────────────────────┴─> safety filter ─ u ─> plant
///
/// With the funnel off, a FunnelMonitor replaces controller and activation (it only
/// detects leaving the funnel) and u = u_RL. Two sinks record the logged signals
/// every log_period and the running maxima of |e1|, |e2| at every step.
struct DockingDiagram {
  std::unique_ptr<Diagram> diagram;
  const SatellitePlant* plant = nullptr;
  const TrajectorySource* reference = nullptr;
  const FunnelController* funnel = nullptr;          ///< null with the funnel off
  const FunnelMonitor* monitor = nullptr;            ///< null with the funnel on
  const DwellTimeActivation* activation = nullptr;   ///< null with the funnel off
  const SafetyFilter* filter = nullptr;
  const SampledPolicy* policy = nullptr;
  const VectorLogSink* logger = nullptr;             ///< columns LogColumns() (without t); null if log_period is 0
  const RunningMaximumSink* peaks = nullptr;         ///< (|e1|, |e2|)

  /// Names of the logged columns after t: the 18 state names, u1..u9, the 9
  /// reference names (x_ref, ...), e1_norm, e2_norm, alpha, u_funnel1..9, u_rl1..9.
  static const std::vector<std::string>& LogColumns();
};

/// The reference a scenario names ("paper": the seed's PaperReference).
std::shared_ptr<const Trajectory> MakeScenarioReference(const DockingScenario& scenario);
/// The funnel function a scenario names.
FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario);

/// Wires plant, reference, funnel controller (or monitor), activation, safety filter,
/// sampled `policy` (its observation: the plant state, 18) and loggers as `scenario`
/// says. Throws std::invalid_argument for an invalid scenario or a policy whose
/// sizes are not 18 -> 9.
DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy);

}  // namespace safedock
