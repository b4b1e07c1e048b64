#include "safedock/diagrams/docking/docking_episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "safedock/common/format.h"
#include "safedock/common/random_numbers.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/diagrams/simulator_status.h"
#include "safedock/systems/control/activity_recorder.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/funnel_violation.h"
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

// The first component of e outside the funnel at the current time (the seed's sampled
// test, DockingEnvironment::IsTerminal); records the exit and |e| there and returns true.
bool SampledExit(const DockingDiagram& docking, const Context& root, DockingEpisodeResult* r, double* e_norm) {
  const Context& c = docking.diagram->GetSubsystemContext(*docking.monitor, root);
  const Eigen::VectorXd& e = docking.monitor->GetOutputPort("e").Eval(c);
  const double phi = docking.monitor->funnel().phi(c.get_time());
  const int outside = FirstComponentOutside(e, 1.0 / phi);
  if (outside < 0) return false;
  *e_norm = e.norm();
  r->violated = true;
  r->violation_time = c.get_time();
  r->violation_which = "e1";
  r->violation_value = phi * e.norm();
  r->violation_component = outside;
  r->violation_message = "component " + std::to_string(outside + 1) + " of e left the funnel at the sample t = " +
                         FormatDouble(c.get_time()) + " s";
  return true;
}

// Records a funnel exit (a witness's termination or the controller's FunnelViolation)
// and returns the step's reward, as DockingEnvironment charges it: |e| at the exit is
// |e1| / phi; an exit through |e2| = 1 is charged as |e| at the radius.
double RecordFunnelExit(const DockingScenario& s, double time, const std::string& which, double value,
                        std::string message, std::string source, DockingEpisodeResult* r) {
  r->violated = true;
  r->violation_source = std::move(source);
  r->violation_time = time;
  r->violation_which = which;
  r->violation_value = value;
  r->violation_message = std::move(message);
  const double phi = MakeScenarioFunnel(s).phi(time);
  return DockingExitReward(s, time, which == "e1" ? value / phi : 1.0 / phi);
}

// Where an integration failure counts as reaching the funnel's boundary: |e1| or |e2|
// within this of 1 at the last accepted step.
constexpr double kBoundaryTolerance = 1.0 - 1e-3;

// The larger of the recorded max |e1|, max |e2| so far.
double BoundaryReached(const DockingDiagram& docking, const Context& root) {
  const auto& peaks = docking.peaks->GetRecord(docking.diagram->GetSubsystemContext(*docking.peaks, root));
  return std::max(peaks.maximum[0], peaks.maximum[1]);
}

// Runs the policy periods to the horizon, summing the seed's per-step rewards in the
// order DiagramEnvironment does: r_k = tracking(t_{k+1}) + running(t_{k+1}) - running(t_k).
void RunPolicySteps(const DockingDiagram& docking, Simulator* sim, DockingEpisodeResult* r) {
  const DockingScenario& s = docking.scenario;
  const Diagram& diagram = *docking.diagram;
  const OutputPort& tracking = diagram.GetOutputPort("tracking_reward");
  const OutputPort& running = diagram.GetOutputPort("running_reward");
  const bool sampled_test = docking.monitor != nullptr && !docking.monitor->stop_at_exit();
  const int steps = static_cast<int>(std::round(s.horizon / s.policy_period));
  for (int k = 0; k < steps; ++k) {
    const double running_before = running.Eval(sim->get_context())[0];
    SimulatorStatus status;
    try {
      // The last period ends at the horizon exactly: an accumulated 0.1 + 599 * 0.1 would
      // pass it by an ulp, where a reference may end (its velocity jumping to 0).
      status = sim->AdvanceTo(k + 1 == steps ? s.horizon : s.policy_period + static_cast<double>(k) * s.policy_period);
    } catch (const IntegrationFailure& failure) {
      // Driven to the boundary (e.g. with saturated actuators) the funnel law is
      // singular: steps shrink without end before the witness sees the exit.
      // With measurement noise it is the filter's measured error that nears the
      // boundary: a measured exit unless the true error is there too.
      const double boundary = BoundaryReached(docking, sim->get_context());
      const bool at_boundary = boundary >= kBoundaryTolerance;
      if (!at_boundary && docking.noise == nullptr) throw;
      const std::string source = !at_boundary                  ? "the filter's measured error"
                                 : docking.true_error_monitor ? docking.true_error_monitor->GetSystemPathname()
                                                              : "";
      r->episode_return += RecordFunnelExit(s, sim->get_context().get_time(), "e2", std::max(boundary, 0.0),
                                            "the integrator could not go on at max |e2| = " + FormatDouble(boundary) +
                                                " (the funnel law is singular at the boundary): " + failure.what(),
                                            source, r);
      r->violation_singular = true;
      r->policy_steps = k + 1;
      return;
    } catch (const FunnelViolation& v) {
      // With the funnel controller in the loop an exit is a singularity (u_funnel is
      // unbounded there): a method that cannot step across fails at it instead of
      // letting the witness terminate. Count it as the exit all the same.
      r->episode_return += RecordFunnelExit(s, v.time(), std::string(v.which()), v.value(), v.what(), "", r);
      r->policy_steps = k + 1;
      return;
    }
    if (const FunnelExit* exit = status.maybe_get_payload<FunnelExit>()) {
      r->episode_return += RecordFunnelExit(s, exit->time, exit->which, exit->value, FormatSimulatorStatus(status),
                                          status.system_path, r);
      r->policy_steps = k + 1;
      return;
    }
    if (status.terminated()) {
      throw std::runtime_error("RunDockingEpisode: the episode ended by an unexpected termination: " +
                               FormatSimulatorStatus(status));
    }
    const Context& c = sim->get_context();
    double reward = tracking.Eval(c)[0];
    reward += running.Eval(c)[0] - running_before;
    double e_norm = 0.0;
    if (sampled_test && SampledExit(docking, c, r, &e_norm)) reward = DockingExitReward(s, c.get_time(), e_norm);
    r->episode_return += reward;
    r->policy_steps = k + 1;
    if (r->violated) return;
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
  Context& context = sim.get_mutable_context();
  diagram.GetMutableSubsystemContext(*docking.plant, &context).SetContinuousState(scenario.initial_state);
  docking.policy->SetSeed(&diagram.GetMutableSubsystemContext(*docking.policy, &context), seed);
  if (docking.noise != nullptr) {
    docking.noise->SetSeed(&diagram.GetMutableSubsystemContext(*docking.noise, &context), DockingNoiseSeed(seed));
  }
  ReserveDockingLog(docking, &context);
  DockingEpisodeResult r;
  r.seed = seed;
  r.filter = docking.filter_name();
  RunPolicySteps(docking, &sim, &r);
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
