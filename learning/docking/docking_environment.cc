#include "safedock/learning/docking/docking_environment.h"

#include <algorithm>
#include <stdexcept>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock::rl {

namespace {

DiagramEnvironmentConfig DockingConfig(const DockingTask& task) {
  const DockingScenario& s = task.scenario;
  DiagramEnvironmentConfig c;
  c.action_port = "u_rl";
  c.observation_port = "observation";
  c.reward_port = "tracking_reward";
  c.reward_timing = RewardTiming::kAfterStep;
  c.running_reward_port = "running_reward";
  c.step_period = s.policy_period;
  c.horizon = s.horizon;
  c.horizon_is_terminal = true;
  c.action_lower = s.action_lower;
  c.action_upper = s.action_upper;
  c.integrator = s.integrator;
  return c;
}

std::shared_ptr<const Diagram> DiagramOf(const std::shared_ptr<const DockingTask>& task) {
  if (!task) throw std::invalid_argument("DockingEnvironment: the task is null");
  return std::shared_ptr<const Diagram>(task, task->docking.diagram.get());
}

}  // namespace

std::shared_ptr<const DockingTask> DockingTask::Make(const DockingScenario& scenario, DockingObservation observation,
                                                     FunnelExitTest exit_test,
                                                     std::shared_ptr<const ConfigurationClearance> clearance,
                                                     bool end_at_funnel_exit) {
  if (!end_at_funnel_exit && exit_test != FunnelExitTest::kSampledComponents) {
    throw std::invalid_argument("DockingTask: episodes that go on past the funnel exit need the sampled exit test "
                                "(the continuous one stops the run at the exit)");
  }
  auto task = std::make_shared<DockingTask>();
  task->end_at_funnel_exit = end_at_funnel_exit;
  task->scenario = scenario;
  task->observation = observation;
  task->exit_test = exit_test;
  task->docking = MakeLearningDockingDiagram(scenario, observation, exit_test, nullptr, std::move(clearance));
  return task;
}

DockingEnvironment::DockingEnvironment(std::shared_ptr<const DockingTask> task)
    : DiagramEnvironment(DiagramOf(task), DockingConfig(*task)),
      task_(std::move(task)),
      driver_(task_->docking, task_->end_at_funnel_exit) {}

void DockingEnvironment::SetInitialConditions(Context* context, std::uint64_t seed) {
  driver_.Initialize(context, seed);
  violated_ = false;
  violation_time_ = 0.0;
  violation_e1_ = 0.0;
  violation_component_ = -1;
}

DiagramEnvironment::StepAdvance DockingEnvironment::AdvanceStep(Simulator* simulator, int k) {
  const DockingPolicyStep step = driver_.Advance(simulator, k);
  if (step.exit && !violated_) {  // the first exit (a run that goes on past it records only that)
    const DockingExit& exit = *step.exit;
    violated_ = true;
    violation_time_ = exit.time;
    violation_component_ = exit.component;
    // |e1| there: phi |e| for a sampled exit or one through e1; 1 through e2.
    violation_e1_ = exit.which == "e1" ? exit.value : 1.0;
  }
  return {step.reward, step.ends_episode};
}

EpisodeMetrics DockingEnvironment::GetEpisodeMetrics() const {
  const DockingDiagram& d = task_->docking;
  const Context& c = context();
  const Diagram& diagram = *d.diagram;
  const double end_time = violated_ ? violation_time_ : c.get_time();
  const auto& peaks = d.peaks->GetRecord(diagram.GetSubsystemContext(*d.peaks, c));
  double max_e1 = std::max(0.0, peaks.maximum[0]);
  const double max_e2 = std::max(0.0, peaks.maximum[1]);
  if (violated_) max_e1 = std::max(max_e1, violation_e1_);
  const auto record = d.GetInterventions(c);
  const double interventions = static_cast<double>(record.onsets.size());
  const double active = end_time > 0.0 ? record.ActiveTime(end_time) / end_time : 0.0;
  const auto& funnel_peak = d.funnel_input_peak->GetRecord(diagram.GetSubsystemContext(*d.funnel_input_peak, c));
  const double cost = diagram.GetSubsystemContext(*d.intervention_cost, c).get_continuous_state_vector()[0];
  EpisodeMetrics metrics{{"violated", violated_ ? 1.0 : 0.0},
          {"end_time", end_time},
          {"interventions", interventions},
          {"active_fraction", active},
          {"max_e1", max_e1},
          {"max_e2", max_e2},
          {"peak_funnel_input", std::max(0.0, funnel_peak.maximum[0])},
          {"intervention_cost", cost},
          {"exit_component", static_cast<double>(violation_component_ + 1)}};
  if (d.clearance_monitor != nullptr) {
    const Clearance closest = d.MinClearance(c);
    metrics.insert(metrics.end(), {{"min_target_distance", closest.to_obstacles},
                                   {"min_clearance", closest.smallest},
                                   {"collided", closest.smallest <= 0.0 ? 1.0 : 0.0}});
  }
  return metrics;
}

VectorLog DockingEnvironment::GetLog() const {
  const DockingDiagram& d = task_->docking;
  if (d.logger == nullptr) return VectorLog{};
  return d.logger->GetLog(d.diagram->GetSubsystemContext(*d.logger, context()));
}

std::string DockingEnvironment::GetLogCsv() const {
  DockingEpisodeResult r;
  r.log = GetLog();
  return DockingEpisodeCsv(r, task_->scenario);
}

}  // namespace safedock::rl
