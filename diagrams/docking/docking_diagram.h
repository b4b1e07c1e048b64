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
class Integrator;

/// What a learning policy observes in the docking loop.
enum class DockingObservation {
  kSeed,  ///< the seed paper's: the plant state (q, qdot), 18
  kFull,  ///< default: the plant state, e = y - y_ref (9), e_dot (9) and t / T (1), 37
};

/// How a learning episode without the funnel controller decides that the error left
/// the funnel (the pure-RL reward's penalty, the episode's end, the violation counts).
enum class FunnelExitTest {
  /// The seed's, the default: some component leaves its bound, |e_i(t_k)| > 1/phi(t_k),
  /// tested at the policy's sampling instants t_k only. The monitor only watches.
  kSampledComponents,
  /// Stricter: the first instant the Euclidean norm reaches the radius,
  /// |e(t)| = 1/phi(t), located between samples by the monitor's witness.
  kContinuousNorm,
};

/// "sampled" or "continuous" (the names of the training config).
const char* FunnelExitTestName(FunnelExitTest test);

/// The first component i with |e_i| > radius, or -1 if every component lies within
/// [-radius, radius] (the seed's component-wise test at one instant).
int FirstComponentOutside(const Eigen::Ref<const Eigen::VectorXd>& e, double radius);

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
  /// Learning diagrams only (else null): the running integral of
  /// alpha |u_funnel - u_rl| [input units x s] and the running maximum of |alpha u_funnel|.
  const Integrator* intervention_cost = nullptr;
  const RunningMaximumSink* funnel_input_peak = nullptr;

  /// Names of the logged columns after t: the 18 state names, u1..u9, the 9
  /// reference names (x_ref, ...), e1_norm, e2_norm, alpha, u_funnel1..9, u_rl1..9.
  static const std::vector<std::string>& LogColumns();
  /// Names of the observation entries of a learning diagram.
  static std::vector<std::string> ObservationNames(DockingObservation observation);
};

/// The reference a scenario names ("paper": the seed's PaperReference; otherwise the path of a
/// planned reference file, read by LoadReferenceFile, relative to the working directory).
std::shared_ptr<const Trajectory> MakeScenarioReference(const DockingScenario& scenario);
/// The funnel function a scenario names.
FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario);

/// Wires plant, reference, funnel controller (or monitor), activation, safety filter,
/// sampled `policy` (its observation: the plant state, 18) and loggers as `scenario`
/// says. Throws std::invalid_argument for an invalid scenario or a policy whose
/// sizes are not 18 -> 9.
DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy);

/// The same loop for a learner that acts from outside: no policy block; the
/// diagram's input "u_rl" (9, the plant-input units of the action bounds) feeds the
/// safety filter directly. Exported outputs: "state" (18), "observation" (as
/// `observation` says), "tracking_reward" = (1 - |e|)/10 (|e| the Euclidean norm of
/// y - y_ref), "running_reward" = -integral_0^t alpha |u_funnel - u_rl| dt (an
/// Integrator; 0 with the funnel off). The sink `funnel_input_peak` records the
/// running maximum of |alpha u_funnel| over accepted steps. The seed's per-step reward is
/// tracking_reward(t_{k+1}) + running_reward(t_{k+1}) - running_reward(t_k).
/// With the funnel off, `exit_test` kContinuousNorm lets the monitor stop the run at
/// the exit (a termination with a FunnelExit); kSampledComponents makes it watch only, and the
/// environment tests the samples.
DockingDiagram MakeLearningDockingDiagram(const DockingScenario& scenario, DockingObservation observation,
                                          FunnelExitTest exit_test = FunnelExitTest::kSampledComponents);

}  // namespace safedock
