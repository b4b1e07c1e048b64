#include "safedock/learning/docking/docking_environment.h"

#include <algorithm>
#include <stdexcept>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/simulator_status.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/funnel_violation.h"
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
    : DiagramEnvironment(DiagramOf(task), DockingConfig(*task)), task_(std::move(task)) {}

void DockingEnvironment::SetInitialConditions(Context* context, std::uint64_t) {
  const DockingDiagram& d = task_->docking;
  d.diagram->GetMutableSubsystemContext(*d.plant, context).SetContinuousState(task_->scenario.initial_state);
  ReserveDockingLog(d, context);
  violated_ = false;
  violation_time_ = 0.0;
  violation_e1_ = 0.0;
  violation_component_ = -1;
  violation_which_.clear();
}

void DockingEnvironment::EndAtExit(double time, double e_norm, double* reward) {
  violated_ = true;
  violation_time_ = time;
  *reward = DockingExitReward(task_->scenario, time, e_norm);
}

bool DockingEnvironment::IsTerminal(const Context& context, double* reward) {
  const DockingDiagram& d = task_->docking;
  if (d.monitor == nullptr || task_->exit_test != FunnelExitTest::kSampledComponents) return false;
  const Eigen::VectorXd& e = d.monitor->GetOutputPort("e").Eval(d.diagram->GetSubsystemContext(*d.monitor, context));
  const double t = context.get_time();
  const double phi = d.monitor->funnel().phi(t);
  const int outside = FirstComponentOutside(e, 1.0 / phi);
  if (outside < 0 || (violated_ && !task_->end_at_funnel_exit)) return false;
  violation_component_ = outside;
  violation_which_ = "component " + std::to_string(outside + 1);
  violation_e1_ = phi * e.norm();
  if (!task_->end_at_funnel_exit) {  // record the first exit, go on
    double ignored = 0.0;
    EndAtExit(t, e.norm(), &ignored);
    return false;
  }
  EndAtExit(t, e.norm(), reward);
  return true;
}

void DockingEnvironment::OnTermination(const SimulatorStatus& status, const Context& context, double* reward) {
  const FunnelExit* exit = status.maybe_get_payload<FunnelExit>();
  if (exit == nullptr) {
    DiagramEnvironment::OnTermination(status, context, reward);
    return;
  }
  EndAtFunnelExit(exit->time, exit->which, exit->value, reward);
}

bool DockingEnvironment::OnStepError(const std::exception& error, const Context&, double* reward) {
  // With the funnel controller in the loop an exit is a singularity (u_funnel is
  // unbounded there): a method that cannot step across fails at it with the
  // controller's FunnelViolation instead of letting its witness terminate.
  const auto* v = dynamic_cast<const FunnelViolation*>(&error);
  if (v == nullptr) return false;
  EndAtFunnelExit(v->time(), std::string(v->which()), v->value(), reward);
  return true;
}

void DockingEnvironment::EndAtFunnelExit(double time, const std::string& which, double value, double* reward) {
  violation_which_ = which;
  // |e| at the exit: |e1| = phi |e| = 1 for an exit through the e1 boundary. An exit
  // through |e2| = 1 (only the funnel controller watches e2, and its theorem rules
  // that out) is charged as if |e| had reached the radius.
  const bool e1 = which == "e1";
  const double phi = MakeScenarioFunnel(task_->scenario).phi(time);
  const double e_norm = e1 ? value / phi : 1.0 / phi;
  violation_e1_ = e1 ? value : 1.0;
  EndAtExit(time, e_norm, reward);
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
