#pragma once
/// @file
/// DockingEnvironment: the seed paper's learning task over the docking loop.

#include <cstdint>
#include <memory>
#include <string>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_episode_driver.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/learning/environments/diagram_environment.h"
#include "safedock/systems/primitives/vector_log_sink.h"

namespace safedock::rl {

/// A learning docking diagram with the scenario it was built from (shared by all
/// environments of a run).
struct DockingTask {
  DockingScenario scenario;
  DockingObservation observation = DockingObservation::kFull;
  FunnelExitTest exit_test = FunnelExitTest::kSampledComponents;  ///< matters with the funnel off
  DockingDiagram docking;  ///< from MakeLearningDockingDiagram(scenario, observation, exit_test, clearance)
  /// Without the funnel: whether an episode ends where the error leaves the funnel (the
  /// paper's protocol, the default). false runs every episode to the horizon, recording
  /// the first exit ("violated", "end_time" = the exit time) but not ending there: what
  /// the policy would have done had nothing stopped it (e.g. whether it then collides).
  /// Only with the sampled exit test.
  bool end_at_funnel_exit = true;

  /// Builds the diagram; with `clearance` (e.g. the planned scene's,
  /// planning/scene_clearance.h) its episodes also report their clearance. Throws
  /// std::invalid_argument for an invalid scenario.
  static std::shared_ptr<const DockingTask> Make(const DockingScenario& scenario, DockingObservation observation,
                                                 FunnelExitTest exit_test = FunnelExitTest::kSampledComponents,
                                                 std::shared_ptr<const ConfigurationClearance> clearance = nullptr,
                                                 bool end_at_funnel_exit = true);
};

/// The paper's docking task: the learner's action (9, in [-1, 1]) is scaled to the
/// scenario's action bounds and held as u_RL over each policy period Delta h; an
/// episode starts at the scenario's initial state and lasts T / Delta h steps (the
/// horizon terminates it: time is part of the task). Rewards, with e = y - y_ref and
/// |.| the Euclidean norm:
///
///   funnel on:  r_k = (1 - |e(t_{k+1})|)/10 - integral_{t_k}^{t_{k+1}} alpha |u_funnel - u_RL| dt
///   funnel off: r_k = (1 - |e(t_{k+1})|)/10 while the error stays in the funnel; the step in which
///               it leaves ends the episode at t_x with
///               r = (1 - |e(t_x)|)/10 - (T - t_x)/Delta h (1 + |e(t_x)|/10).
///               The task's exit test says what "leaves" is: the paper's default
///               (kSampledComponents) ends at the first sampling instant t_x = t_{k+1}
///               with |e_i(t_x)| > 1/phi(t_x) for some component i; kContinuousNorm
///               at the exact instant |e(t_x)| = 1/phi(t_x), found by the monitor's witness.
///
/// The integral is the Integrator of the learning diagram (not a sum of samples).
/// Every step goes through the task's DockingEpisodeDriver, as RunDockingEpisode's
/// do: an exit (a witness's, at the singular boundary, or sampled) is a value.
/// Episode metrics: "violated" (0/1), "end_time" [s], "interventions" (onsets of
/// alpha > 0), "active_fraction", "max_e1", "max_e2" (|e1| = phi|e|, |e2|),
/// "peak_funnel_input" (max |alpha u_funnel|), "intervention_cost" (the integral),
/// "exit_component" (1-9: the first component outside at a sampled exit; 0 otherwise);
/// with a clearance (DockingTask::Make) also "min_target_distance" [m] (the smallest
/// Clearance::to_obstacles), "min_clearance" [m] (the smallest Clearance::smallest) and
/// "collided" (1 if min_clearance <= 0), over the start and every accepted integrator
/// step up to the episode's end (a run without the funnel ends at its exit).
class DockingEnvironment final : public DiagramEnvironment {
 public:
  /// Over `task` (not null, shared).
  explicit DockingEnvironment(std::shared_ptr<const DockingTask> task);

  EpisodeMetrics GetEpisodeMetrics() const override;
  /// The task.
  const DockingTask& task() const { return *task_; }
  /// Whether the current episode left the funnel, and where.
  bool violated() const { return violated_; }
  double violation_time() const { return violation_time_; }
  /// The first component outside the funnel at the exit (the sampled test; -1 for
  /// the continuous test or no exit).
  int violation_component() const { return violation_component_; }
  /// The current episode's trajectory log (DockingDiagram::LogColumns() every
  /// scenario.log_period; empty if that is 0).
  VectorLog GetLog() const;
  /// The episode's log as CSV: t, DockingDiagram::LogColumns(), funnel_radius.
  std::string GetLogCsv() const;

 private:
  void SetInitialConditions(Context* context, std::uint64_t seed) override;
  StepAdvance AdvanceStep(Simulator* simulator, int k) override;

  std::shared_ptr<const DockingTask> task_;
  DockingEpisodeDriver driver_;
  bool violated_ = false;
  double violation_time_ = 0.0;
  double violation_e1_ = 0.0;
  int violation_component_ = -1;
};

}  // namespace safedock::rl
