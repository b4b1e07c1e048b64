#include "safedock/diagrams/docking/docking_episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "safedock/common/format.h"
#include "safedock/common/random_numbers.h"
#include "safedock/diagrams/docking/docking_episode_driver.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/diagrams/simulator_status.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/primitives/sampled_gaussian_noise.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock {

namespace {

void CheckRunnable(const DockingDiagram& docking) {
  if (!docking.diagram) throw std::invalid_argument("RunDockingEpisode: the DockingDiagram holds no diagram");
  if (docking.policy == nullptr) {
    throw std::invalid_argument("RunDockingEpisode: diagram '" + docking.diagram->get_name() +
                                "' has no policy block (it is a learning diagram, whose input u_rl a learner "
                                "drives): build it with MakeDockingDiagram, or run it with DockingEnvironment");
  }
}

void RecordExit(const DockingExit& exit, DockingEpisodeResult* r) {
  r->violated = true;
  r->violation_time = exit.time;
  r->violation_which = exit.which;
  r->violation_value = exit.value;
  r->violation_component = exit.component;
  r->violation_message = exit.message;
  r->violation_source = exit.source;
  r->violation_singular = exit.kind == DockingExit::Kind::kSingular;
}

// Runs the policy periods to the horizon or the exit, summing the paper's rewards.
void RunPolicySteps(const DockingEpisodeDriver& driver, Simulator* sim, DockingEpisodeResult* r) {
  for (int k = 0; k < driver.num_steps(); ++k) {
    const DockingPolicyStep step = driver.Advance(sim, k);
    r->episode_return += step.reward;
    r->policy_steps = k + 1;
    if (step.exit) RecordExit(*step.exit, r);
    if (step.ends_episode) return;
  }
}

void ReadRecords(const DockingDiagram& docking, const Context& context, DockingEpisodeResult* r) {
  const Diagram& diagram = *docking.diagram;
  const auto& peaks = docking.peaks->GetRecord(diagram.GetSubsystemContext(*docking.peaks, context));
  r->max_e1_norm = peaks.maximum[0];
  r->max_e2_norm = peaks.maximum[1];
  // With measurement noise the peaks are the true error's; an exit the filter measured
  // (its own, noisy error) does not raise them.
  const bool measured_exit = docking.true_error_monitor != nullptr &&
                             r->violation_source != docking.true_error_monitor->GetSystemPathname();
  r->violation_measured = r->violated && measured_exit;
  if (r->violated && !measured_exit) {
    if (r->violation_which == "e1") r->max_e1_norm = std::max(r->max_e1_norm, r->violation_value);
    if (r->violation_which == "e2") r->max_e2_norm = std::max(r->max_e2_norm, r->violation_value);
  }
  const auto record = docking.GetInterventions(context);
  r->onsets = record.onsets;
  r->releases = record.releases;
  r->active_time_fraction = r->end_time > 0.0 ? record.ActiveTime(r->end_time) / r->end_time : 0.0;
  r->intervention_cost =
      diagram.GetSubsystemContext(*docking.intervention_cost, context).get_continuous_state_vector()[0];
  const auto& peak = docking.funnel_input_peak->GetRecord(diagram.GetSubsystemContext(*docking.funnel_input_peak, context));
  r->peak_correction = std::max(0.0, peak.maximum[0]);
  if (docking.clearance_monitor != nullptr) {
    const Clearance closest = docking.MinClearance(context, &r->min_clearance_time);
    r->has_clearance = true;
    r->min_target_distance = closest.to_obstacles;
    r->min_clearance = closest.smallest;
    r->collided = closest.smallest <= 0.0;
  }
  if (docking.logger != nullptr) r->log = docking.logger->GetLog(diagram.GetSubsystemContext(*docking.logger, context));
}

}  // namespace

void ReserveDockingLog(const DockingDiagram& docking, Context* context) {
  const DockingScenario& s = docking.scenario;
  if (docking.logger == nullptr || !(s.log_period > 0.0)) return;
  const double samples = s.horizon / s.log_period + 4.0;
  if (!(samples < 1e8)) {
    throw std::invalid_argument("the scenario's horizon / log_period = " + FormatDouble(samples - 4.0) +
                                " log samples is more than 1e8; raise log_period");
  }
  docking.logger->GetMutableLog(&docking.diagram->GetMutableSubsystemContext(*docking.logger, context))
      .Reserve(static_cast<int>(samples));
}

DockingEpisodeResult RunDockingEpisode(const DockingDiagram& docking, std::uint64_t seed) {
  CheckRunnable(docking);
  const auto start = std::chrono::steady_clock::now();
  const DockingScenario& scenario = docking.scenario;
  const Diagram& diagram = *docking.diagram;
  Simulator sim(diagram, nullptr, scenario.integrator);
  const DockingEpisodeDriver driver(docking);
  driver.Initialize(&sim.get_mutable_context(), seed);
  DockingEpisodeResult r;
  r.seed = seed;
  r.filter = docking.filter_name();
  RunPolicySteps(driver, &sim, &r);
  const Context& final_context = sim.get_context();
  r.end_time = r.violated ? r.violation_time : final_context.get_time();
  ReadRecords(docking, final_context, &r);
  const SimulatorStatistics stats = sim.get_statistics();
  r.steps = stats.steps;
  r.derivative_evaluations = stats.derivative_evaluations;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::uint64_t DockingNoiseSeed(std::uint64_t seed) {
  return SplitMix64(seed ^ 0x6e6f697365ULL);  // salted with "noise"
}

double DockingExitReward(const DockingScenario& scenario, double time, double e_norm) {
  return (1.0 - e_norm) / 10.0 - (scenario.horizon - time) / scenario.policy_period * (1.0 + e_norm / 10.0);
}

std::string DockingEpisodeCsv(const DockingEpisodeResult& result, const DockingScenario& scenario) {
  const FunnelFunction phi = MakeScenarioFunnel(scenario);
  std::string out = "t";
  for (const auto& c : DockingDiagram::LogColumns()) out += "," + c;
  out += ",funnel_radius\n";
  const VectorLog& log = result.log;
  for (int i = 0; i < log.num_samples(); ++i) {
    out += FormatDouble(log.time(i));
    const auto v = log.value(i);
    for (Eigen::Index j = 0; j < v.size(); ++j) out += "," + FormatDouble(v[j]);
    out += "," + FormatDouble(phi.radius(log.time(i))) + "\n";
  }
  return out;
}

}  // namespace safedock
