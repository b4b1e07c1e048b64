#include "safedock/diagrams/docking/docking_episode.h"

#include <chrono>
#include <cmath>

#include "safedock/common/csv.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_violation.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock {

DockingEpisodeResult RunDockingEpisode(const DockingDiagram& docking, const DockingScenario& scenario,
                                       std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const Diagram& diagram = *docking.diagram;
  Simulator sim(diagram, nullptr, scenario.integrator);
  Context& context = sim.get_mutable_context();
  diagram.GetMutableSubsystemContext(*docking.plant, &context).SetContinuousState(scenario.initial_state);
  docking.policy->SetSeed(&diagram.GetMutableSubsystemContext(*docking.policy, &context), seed);
  if (docking.logger != nullptr) {
    docking.logger->GetMutableLog(&diagram.GetMutableSubsystemContext(*docking.logger, &context))
        .Reserve(static_cast<int>(scenario.horizon / scenario.log_period) + 4);
  }
  DockingEpisodeResult r;
  r.seed = seed;
  try {
    const SimulatorStatus status = sim.AdvanceTo(scenario.horizon);
    if (const auto* exit = status.maybe_get_payload<FunnelExit>()) {
      r.violated = true;
      r.violation_time = exit->time;
      r.violation_which = exit->which;
      r.violation_value = exit->value;
      r.violation_message = FormatSimulatorStatus(status);
    }
  } catch (const FunnelViolation& v) {
    // With the funnel controller in the loop an exit is a singularity (u_funnel is
    // unbounded there): a method that cannot step across fails at it instead of
    // letting the witness terminate. Count it as the exit all the same.
    r.violated = true;
    r.violation_time = v.time();
    r.violation_which = std::string(v.which());
    r.violation_value = v.value();
    r.violation_message = v.what();
  }
  const Context& final_context = sim.get_context();
  r.end_time = r.violated ? r.violation_time : final_context.get_time();
  const auto& peaks = docking.peaks->GetRecord(diagram.GetSubsystemContext(*docking.peaks, final_context));
  r.max_e1_norm = peaks.maximum[0];
  r.max_e2_norm = peaks.maximum[1];
  if (r.violated) {
    if (r.violation_which == "e1") r.max_e1_norm = std::max(r.max_e1_norm, r.violation_value);
    if (r.violation_which == "e2") r.max_e2_norm = std::max(r.max_e2_norm, r.violation_value);
  }
  if (docking.activation != nullptr) {
    const auto record =
        docking.activation->GetInterventions(diagram.GetSubsystemContext(*docking.activation, final_context));
    r.onsets = record.onsets;
    r.releases = record.releases;
    r.active_time_fraction = r.end_time > 0.0 ? record.ActiveTime(r.end_time) / r.end_time : 0.0;
  }
  const SimulatorStatistics stats = sim.get_statistics();
  r.steps = stats.steps;
  r.derivative_evaluations = stats.derivative_evaluations;
  if (docking.logger != nullptr) {
    r.log = docking.logger->GetLog(diagram.GetSubsystemContext(*docking.logger, final_context));
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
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
