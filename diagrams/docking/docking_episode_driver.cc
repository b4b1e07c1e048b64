#include "safedock/diagrams/docking/docking_episode_driver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "safedock/common/format.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/diagrams/simulator_status.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/primitives/sampled_gaussian_noise.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock {

namespace {

// Where an integration failure counts as reaching the funnel's boundary: |e1| or |e2|
// within this of 1 at the last accepted step.
constexpr double kBoundaryTolerance = 1.0 - 1e-3;

const DockingDiagram& Checked(const DockingDiagram& docking) {
  if (!docking.diagram) throw std::invalid_argument("DockingEpisodeDriver: the DockingDiagram holds no diagram");
  return docking;
}

}  // namespace

DockingEpisodeDriver::DockingEpisodeDriver(const DockingDiagram& docking, bool end_at_sampled_exit)
    : docking_(Checked(docking)),
      end_at_sampled_exit_(end_at_sampled_exit),
      sampled_test_(docking.monitor != nullptr && !docking.monitor->stop_at_exit()),
      num_steps_(static_cast<int>(std::round(docking.scenario.horizon / docking.scenario.policy_period))),
      tracking_index_(docking.diagram->GetOutputPort("tracking_reward").get_index()),
      running_index_(docking.diagram->GetOutputPort("running_reward").get_index()) {}

double DockingEpisodeDriver::PeriodEnd(int k) const {
  const DockingScenario& s = docking_.scenario;
  // The last period ends at the horizon exactly: an accumulated 0.1 + 599 * 0.1 would
  // pass it by an ulp, where a reference may end (its velocity jumping to 0).
  return k + 1 == num_steps_ ? s.horizon : s.policy_period + static_cast<double>(k) * s.policy_period;
}

void DockingEpisodeDriver::Initialize(Context* context, std::uint64_t seed) const {
  const DockingDiagram& d = docking_;
  d.diagram->GetMutableSubsystemContext(*d.plant, context).SetContinuousState(d.scenario.initial_state);
  if (d.policy != nullptr) d.policy->SetSeed(&d.diagram->GetMutableSubsystemContext(*d.policy, context), seed);
  if (d.noise != nullptr) {
    d.noise->SetSeed(&d.diagram->GetMutableSubsystemContext(*d.noise, context), DockingNoiseSeed(seed));
  }
  ReserveDockingLog(d, context);
}

DockingPolicyStep DockingEpisodeDriver::Exit(DockingExit exit) const {
  const double phi = FunnelFromSpec(docking_.scenario.funnel).phi(exit.time);
  if (exit.kind != DockingExit::Kind::kSampled) {
    // |e| at the exit: |e1| / phi through the e1 boundary; an exit through |e2| = 1
    // (only the funnel controller watches e2) is charged as |e| at the radius.
    exit.e_norm = exit.which == "e1" ? exit.value / phi : 1.0 / phi;
  }
  DockingPolicyStep step;
  step.reward = DockingExitReward(docking_.scenario, exit.time, exit.e_norm);
  step.exit = std::move(exit);
  step.ends_episode = true;
  return step;
}

// A failed advance: a funnel block outside its funnel (its payload says where), or
// the method giving up near the boundary; anything else is rethrown as the error it is.
DockingPolicyStep DockingEpisodeDriver::Failed(const Simulator& sim, const SimulatorStatus& status) const {
  if (const FunnelExit* at = status.maybe_get_payload<FunnelExit>()) {
    // With the funnel controller in the loop an exit is a singularity (u_funnel is
    // unbounded there): a method that cannot step across fails at it instead of
    // letting the witness terminate. It is the exit all the same.
    return Exit({DockingExit::Kind::kBoundary, at->time, at->which, at->value, -1, 0.0, status.message, at->source});
  }
  if (!status.method_failed) std::rethrow_exception(status.error);
  // Driven to the boundary (e.g. with saturated actuators) the funnel law is singular:
  // steps shrink without end before the witness sees the exit. With measurement noise
  // it is the filter's measured error that nears the boundary: a measured exit unless
  // the true error is there too.
  const auto& peaks = docking_.peaks->GetRecord(docking_.diagram->GetSubsystemContext(*docking_.peaks, sim.get_context()));
  const double boundary = std::max(peaks.maximum[0], peaks.maximum[1]);
  const bool at_boundary = boundary >= kBoundaryTolerance;
  if (!at_boundary && docking_.noise == nullptr) std::rethrow_exception(status.error);
  const std::string source = !at_boundary                  ? "the filter's measured error"
                             : docking_.true_error_monitor ? docking_.true_error_monitor->GetSystemPathname()
                                                           : "";
  return Exit({DockingExit::Kind::kSingular, sim.get_context().get_time(), "e2", std::max(boundary, 0.0), -1, 0.0,
               "the integrator could not go on at max |e2| = " + FormatDouble(boundary) +
                   " (the funnel law is singular at the boundary): " + status.message,
               source});
}

// The paper's sampled test at the current time: the first component of e outside.
std::optional<DockingExit> DockingEpisodeDriver::SampledExit(const Context& root) const {
  const FunnelMonitor& monitor = *docking_.monitor;
  const Context& c = docking_.diagram->GetSubsystemContext(monitor, root);
  const Eigen::VectorXd& e = monitor.GetOutputPort("e").Eval(c);
  const double phi = monitor.funnel().phi(c.get_time());
  const int outside = FirstComponentOutside(e, 1.0 / phi);
  if (outside < 0) return std::nullopt;
  return DockingExit{DockingExit::Kind::kSampled,
                     c.get_time(),
                     "e1",
                     phi * e.norm(),
                     outside,
                     e.norm(),
                     "component " + std::to_string(outside + 1) + " of e left the funnel at the sample t = " +
                         FormatDouble(c.get_time()) + " s",
                     monitor.GetSystemPathname()};
}

DockingPolicyStep DockingEpisodeDriver::Advance(Simulator* sim, int k) const {
  const Diagram& diagram = *docking_.diagram;
  const OutputPort& running = diagram.get_output_port(running_index_);
  const double running_before = running.Eval(sim->get_context())[0];
  const SimulatorStatus status = sim->TryAdvanceTo(PeriodEnd(k));
  if (status.failed()) return Failed(*sim, status);
  if (const FunnelExit* exit = status.maybe_get_payload<FunnelExit>()) {
    return Exit({DockingExit::Kind::kWitness, exit->time, exit->which, exit->value, -1, 0.0,
                 FormatSimulatorStatus(status), status.system_path});
  }
  if (status.terminated()) {
    throw std::runtime_error("DockingEpisodeDriver: the episode ended by an unexpected termination: " +
                             FormatSimulatorStatus(status));
  }
  const Context& c = sim->get_context();
  DockingPolicyStep step;
  step.reward = diagram.get_output_port(tracking_index_).Eval(c)[0];
  step.reward += running.Eval(c)[0] - running_before;
  if (!sampled_test_) return step;
  if (std::optional<DockingExit> exit = SampledExit(c)) {
    if (end_at_sampled_exit_) return Exit(std::move(*exit));
    step.exit = std::move(exit);
  }
  return step;
}

}  // namespace safedock
