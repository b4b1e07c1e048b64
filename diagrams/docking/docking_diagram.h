#pragma once
/// @file
/// MakeDockingDiagram: the paper's guarded control loop as one diagram.

#include <memory>
#include <string>
#include <vector>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/safety_layer.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock {

class SatellitePlant;
class TrajectorySource;
class FunnelMonitor;
class FunnelFunction;
class SampledPolicy;
class Policy;
class Trajectory;
class VectorLogSink;
class RunningMaximumSink;
class ClearanceMonitor;
class Integrator;
class SampledGaussianNoise;

/// What a learning policy observes in the docking loop.
enum class DockingObservation {
  kSeed,  ///< the paper's: the plant state (q, qdot), 18 (named "seed" in files)
  kFull,  ///< default: the plant state, e = y - y_ref (9), e_dot (9) and t / T (1), 37
};

/// How a learning episode without the funnel controller decides that the error left
/// the funnel (the pure-RL reward's penalty, the episode's end, the violation counts).
enum class FunnelExitTest {
  /// The paper's, the default: some component leaves its bound, |e_i(t_k)| > 1/phi(t_k),
  /// tested at the policy's sampling instants t_k only. The monitor only watches.
  kSampledComponents,
  /// Stricter: the first instant the Euclidean norm reaches the radius,
  /// |e(t)| = 1/phi(t), located between samples by the monitor's witness.
  kContinuousNorm,
};

/// "sampled" or "continuous" (the names of the training config).
const char* FunnelExitTestName(FunnelExitTest test);

/// The first component i with |e_i| > radius, or -1 if every component lies within
/// [-radius, radius] (the paper's component-wise test at one instant).
int FirstComponentOutside(const Eigen::Ref<const Eigen::VectorXd>& e, double radius);

/// Choices of a docking loop beyond its scenario.
struct DockingLoopOptions {
  /// What the policy observes: the policy's observation size must be 18 (kSeed) or 37 (kFull).
  DockingObservation observation = DockingObservation::kSeed;
  /// How an unguarded loop (or one guarded by a filter without a funnel controller)
  /// detects leaving the funnel: kContinuousNorm stops the run at the exit;
  /// kSampledComponents only watches, and RunDockingEpisode tests the samples.
  FunnelExitTest exit_test = FunnelExitTest::kContinuousNorm;
  /// A user's filter (state 18, output 9, input 9) in place of the scenario's
  /// safety_filter, run by a SafetyFilterLayer under its name(), with no guarantee
  /// stated (register it, SafetyLayerRegistry, to choose it by name with a contract).
  std::shared_ptr<const SafetyFilter> filter;
  /// The scene's distance function (e.g. planning's SceneClearance for the scene a
  /// reference was planned in): with it the loop records the running minimum of the
  /// chaser's clearance at every accepted step (DockingDiagram::MinClearance). Null:
  /// no scene, nothing recorded.
  std::shared_ptr<const ConfigurationClearance> clearance;
};

/// The docking loop, the scenario and options it was built from, and typed handles to
/// its blocks (owned by `diagram`; a handle is null where the loop has no such block).
///
///   reference ─ y_ref, y_ref_dot, y_ref_ddot ─┐
///   plant ─ state, y, y_dot ──────────────────┴─> safety layer ─ u ─> actuators ─> plant
///   plant, reference ─> observation ─> sampled policy ─ u_rl ─┘
///
/// The safety layer is the one scenario.safety_filter names in SafetyLayerRegistry
/// (docs/control.md): the paper's dwell-time funnel, the funnel always on, the CBF
/// filter, a user's, or "none" (u = u_rl). A layer that runs no funnel controller
/// gets a FunnelMonitor beside it ("funnel_monitor", `monitor`) that measures |e1|,
/// |e2| and detects leaving the funnel as options.exit_test says.
/// Every loop records the running maxima of |e1|, |e2| at every step, the running
/// integral of the layer's intervention rate and the running maximum of its
/// correction norm; with log_period > 0 a sink logs LogColumns() every log_period.
/// Every loop exports "state" (18), "tracking_reward" = (1 - |e|)/10 and
/// "running_reward" = -intervention_cost (the paper's reward terms, docs/learning.md).
struct DockingDiagram {
  std::unique_ptr<Diagram> diagram;
  DockingScenario scenario;                          ///< what the loop was built from
  DockingLoopOptions options;                        ///< ditto (observation, exit test, user filter)
  bool learning = false;                             ///< u_rl is the diagram's input (no policy block)
  /// The safety layer guarding u_rl (its blocks are in `diagram`); never null.
  std::shared_ptr<const SafetyLayer> layer;
  const SatellitePlant* plant = nullptr;
  const TrajectorySource* reference = nullptr;
  /// The loop's FunnelMonitor, for a layer that measures no transformed errors (null
  /// for the funnel controller's layers, whose controller measures them).
  const FunnelMonitor* monitor = nullptr;
  const SampledPolicy* policy = nullptr;             ///< null in a learning diagram
  const VectorLogSink* logger = nullptr;             ///< columns LogColumns() (without t); null if log_period is 0
  const RunningMaximumSink* peaks = nullptr;         ///< (|e1|, |e2|)
  /// The running integral of the layer's intervention rate [input units x s]: the
  /// paper's alpha |u_funnel - u_rl| for the funnel filters, |u - u_rl| otherwise.
  const Integrator* intervention_cost = nullptr;
  /// The running maximum of the layer's correction norm (|alpha u_funnel| for the
  /// funnel filters, |u - u_rl| otherwise).
  const RunningMaximumSink* funnel_input_peak = nullptr;
  /// The measurement noise on (y, y_dot) (scenario.measurement_noise; null without).
  const SampledGaussianNoise* noise = nullptr;
  /// With measurement noise: the monitor of the plant's true error, which stops the
  /// run where it leaves the funnel; the peaks and the log's e1_norm, e2_norm read it.
  const FunnelMonitor* true_error_monitor = nullptr;
  /// With options.clearance: the ClearanceMonitor on the plant's true state, which
  /// records the running minimum of the clearance; null without.
  const ClearanceMonitor* clearance_monitor = nullptr;

  /// The safety layer's registered name (a user filter's name()).
  const std::string& filter_name() const { return layer->name(); }
  /// What the safety layer promises.
  SafetyContract contract() const { return layer->contract(); }
  /// The interventions so far in `context` (the diagram's), as the layer defines
  /// them: the activation's exact record for the dwell-time funnel, one onset at
  /// t = 0 for the funnel always on, the activity recorder's for a SafetyFilter.
  DwellTimeActivation::Interventions GetInterventions(const Context& context) const;
  /// The smallest clearance seen so far in `context` (the diagram's), over the start
  /// and every accepted integrator step (between steps nothing is checked; the step
  /// is at most the scenario's integrator.max_step), and `time` [s] (if not null)
  /// when the smallest pair distance was seen. +inf before any sample. Throws
  /// std::logic_error if the loop records no clearance (options.clearance was null).
  Clearance MinClearance(const Context& context, double* time = nullptr) const;

  /// Names of the logged columns after t: the 18 state names, u1..u9, the 9
  /// reference names (x_ref, ...), e1_norm, e2_norm, alpha (the filter's activity:
  /// the paper's alpha, 1 for the funnel always on, 1 while the CBF binds),
  /// u_filter1..9 (the filter's correction u - u_rl), u_rl1..9.
  static const std::vector<std::string>& LogColumns();
  /// Names of the observation entries.
  static std::vector<std::string> ObservationNames(DockingObservation observation);
  /// The number of observation entries: 18 or 37.
  static int ObservationSize(DockingObservation observation);
};

/// The reference a scenario names ("paper": the paper's PaperReference; otherwise the path of a
/// planned reference file, read by LoadReferenceFile, relative to the working directory). Throws
/// std::invalid_argument if the initial state breaks the funnel precondition against it.
std::shared_ptr<const Trajectory> MakeScenarioReference(const DockingScenario& scenario);
/// The funnel function a scenario names.
FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario);
/// Wires plant, reference, safety filter, sampled `policy` (it observes what
/// options.observation says) and recorders as `scenario` and `options` say. Throws
/// std::invalid_argument naming the sizes for an invalid scenario, a null policy, a
/// policy whose sizes are not (18 or 37 as options.observation says) -> 9, or a
/// filter whose sizes are not 18, 9, 9.
DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy,
                                  DockingLoopOptions options = {});

/// The same loop for a learner that acts from outside: no policy block; the
/// diagram's input "u_rl" (9, the plant-input units of the action bounds) feeds the
/// safety filter directly, and it also exports "observation" (as `observation` says).
/// The paper's per-step reward is
/// tracking_reward(t_{k+1}) + running_reward(t_{k+1}) - running_reward(t_k).
/// Without a funnel controller, `exit_test` kContinuousNorm lets the monitor stop the
/// run at the exit (a termination with a FunnelExit); kSampledComponents makes it
/// watch only, and the environment tests the samples.
/// `clearance` (may be null) as DockingLoopOptions::clearance.
DockingDiagram MakeLearningDockingDiagram(const DockingScenario& scenario, DockingObservation observation,
                                          FunnelExitTest exit_test = FunnelExitTest::kSampledComponents,
                                          std::shared_ptr<const SafetyFilter> filter = nullptr,
                                          std::shared_ptr<const ConfigurationClearance> clearance = nullptr);

}  // namespace safedock
