#pragma once
/// @file
/// DockingEnvironment: the seed paper's learning task over the docking loop.

#include <cstdint>
#include <memory>
#include <string>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/learning/env/diagram_environment.h"
#include "safedock/systems/primitives/vector_log_sink.h"

namespace safedock::rl {

/// A learning docking diagram with the scenario it was built from (shared by all
/// environments of a run).
struct DockingTask {
  DockingScenario scenario;
  DockingObservation observation = DockingObservation::kFull;
  DockingDiagram docking;  ///< from MakeLearningDockingDiagram(scenario, observation)

  /// Builds the diagram. Throws std::invalid_argument for an invalid scenario.
  static std::shared_ptr<const DockingTask> Make(const DockingScenario& scenario, DockingObservation observation);
};

/// The seed's docking task: the learner's action (9, in [-1, 1]) is scaled to the
/// scenario's action bounds and held as u_RL over each policy period Delta h; an
/// episode starts at the scenario's initial state and lasts T / Delta h steps (the
/// horizon terminates it: time is part of the task). Rewards, with e = y - y_ref and
/// |.| the Euclidean norm:
///
///   funnel on:  r_k = (1 - |e(t_{k+1})|)/10 - integral_{t_k}^{t_{k+1}} alpha |u_funnel - u_RL| dt
///   funnel off: r_k = (1 - |e(t_{k+1})|)/10 while the error stays in the funnel; the step in which
///               it leaves (|e(t)| = 1/phi(t), found exactly by the monitor's witness at t = t_x)
///               ends the episode with r = (1 - |e(t_x)|)/10 - (T - t_x)/Delta h (1 + |e(t_x)|/10).
///
/// The integral is the Integrator of the learning diagram (not a sum of samples).
/// Episode metrics: "violated" (0/1), "end_time" [s], "interventions" (onsets of
/// alpha > 0), "active_fraction", "max_e1", "max_e2" (|e1| = phi|e|, |e2|),
/// "peak_funnel_input" (max |alpha u_funnel|), "intervention_cost" (the integral).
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
  /// The current episode's trajectory log (DockingDiagram::LogColumns() every
  /// scenario.log_period; empty if that is 0).
  VectorLog GetLog() const;
  /// The episode's log as CSV: t, DockingDiagram::LogColumns(), funnel_radius.
  std::string GetLogCsv() const;

 private:
  void SetInitialConditions(Context* context, std::uint64_t seed) override;
  bool OnStepError(const std::exception& error, const Context& context, double* reward) override;

  std::shared_ptr<const DockingTask> task_;
  bool violated_ = false;
  double violation_time_ = 0.0;
  double violation_e1_ = 0.0;
  std::string violation_which_;
};

}  // namespace safedock::rl
