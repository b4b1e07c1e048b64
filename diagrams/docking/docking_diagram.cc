#include "safedock/diagrams/docking/docking_diagram.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/common/trajectories/reference_file.h"
#include "safedock/diagrams/docking/safety_filter_layer.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/docking/paper_reference.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/control/tracking_error.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/docking/clearance_monitor.h"
#include "safedock/systems/docking/docking_reward_signals.h"
#include "safedock/systems/primitives/clock.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/multiplexer.h"
#include "safedock/systems/primitives/demultiplexer.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/primitives/sampled_gaussian_noise.h"
#include "safedock/systems/primitives/saturation.h"
#include "safedock/systems/primitives/vector_log_sink.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock {

const std::vector<std::string>& DockingDiagram::LogColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const auto& n : SatellitePlant::StateNames()) c.push_back(n);
    for (const auto& n : SatellitePlant::InputNames()) c.push_back(n);
    for (int i = 0; i < 9; ++i) c.push_back(SatellitePlant::StateNames()[i] + "_ref");
    c.insert(c.end(), {"e1_norm", "e2_norm", "alpha"});
    for (int i = 1; i <= 9; ++i) c.push_back("u_filter" + std::to_string(i));
    for (int i = 1; i <= 9; ++i) c.push_back("u_rl" + std::to_string(i));
    return c;
  }();
  return columns;
}

std::shared_ptr<const Trajectory> MakeScenarioReference(const DockingScenario& scenario) {
  if (scenario.reference == "paper") return std::make_shared<PaperReference>();
  auto planned = LoadReferenceFile(scenario.reference);  // a planned reference (safedock plan)
  CheckFunnelPrecondition(scenario, *planned);
  return planned;
}

FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario) {
  return FunnelFromSpec(scenario.funnel);
}

std::vector<std::string> DockingDiagram::ObservationNames(DockingObservation observation) {
  const auto& states = SatellitePlant::StateNames();
  std::vector<std::string> names(states.begin(), states.end());
  if (observation == DockingObservation::kFull) {
    for (int i = 0; i < 9; ++i) names.push_back("e_" + SatellitePlant::StateNames()[i]);
    for (int i = 0; i < 9; ++i) names.push_back("e_dot_" + SatellitePlant::StateNames()[i]);
    names.push_back("t_over_T");
  }
  return names;
}

int DockingDiagram::ObservationSize(DockingObservation observation) {
  return observation == DockingObservation::kFull ? 37 : 18;
}

Clearance DockingDiagram::MinClearance(const Context& context, double* time) const {
  if (clearance_monitor == nullptr) {
    throw std::logic_error("DockingDiagram::MinClearance: this loop records no clearance (DockingLoopOptions::clearance "
                           "was null: the scenario's reference names no scene)");
  }
  const auto& record = clearance_monitor->GetRecord(diagram->GetSubsystemContext(*clearance_monitor, context));
  if (time != nullptr) *time = record.smallest_time;
  return record.minimum;
}

DwellTimeActivation::Interventions DockingDiagram::GetInterventions(const Context& context) const {
  return layer->GetInterventions(*diagram, context);
}

namespace {

// The signals every safety filter may read, and where u_rl comes from.
// y, y_dot and state are what the filter and the policy measure: the plant's, or
// with measurement noise the noisy ones (the funnel is judged on the plant's).
struct LoopSignals {
  SatellitePlant* plant;
  TrajectorySource* reference;
  const OutputPort* y;
  const OutputPort* y_dot;
  const OutputPort* state;
  std::function<void(const InputPort&)> connect_u_rl;
};

template <class Block>
void ConnectErrorInputs(DiagramBuilder& b, const LoopSignals& s, const Block& block) {
  b.Connect(*s.y, block.GetInputPort("y"));
  b.Connect(*s.y_dot, block.GetInputPort("y_dot"));
  b.Connect(s.reference->GetOutputPort("y_ref"), block.GetInputPort("y_ref"));
  b.Connect(s.reference->GetOutputPort("y_ref_dot"), block.GetInputPort("y_ref_dot"));
}

// The layer the scenario names, or the options' user filter in a SafetyFilterLayer.
std::shared_ptr<SafetyLayer> ChooseLayer(const DockingScenario& scenario, const DockingLoopOptions& options) {
  if (!options.filter) return MakeSafetyLayer(scenario);
  SafetyContract contract;
  contract.assumptions = "none stated (a SafetyFilter given through DockingLoopOptions::filter)";
  contract.intervention = "an onset of activity > 0";
  return std::make_shared<SafetyFilterLayer>(options.filter->name(), options.filter, contract);
}

// The safety layer and, if it measures no transformed errors, the FunnelMonitor.
SafetyLayerPorts AddSafetyLayer(DiagramBuilder& b, SafetyLayer& layer, const DockingScenario& scenario,
                                const DockingLoopOptions& options, const LoopSignals& s, DockingDiagram* d) {
  const SafetyLayerSignals signals{scenario,
                                   *s.state,
                                   *s.y,
                                   *s.y_dot,
                                   s.reference->GetOutputPort("y_ref"),
                                   s.reference->GetOutputPort("y_ref_dot"),
                                   s.reference->GetOutputPort("y_ref_ddot"),
                                   s.connect_u_rl};
  SafetyLayerPorts f = layer.AddTo(b, signals);
  if (f.e1_norm != nullptr) return f;
  auto* monitor = b.AddSystem<FunnelMonitor>(9, MakeScenarioFunnel(scenario), "funnel_monitor",
                                             options.exit_test == FunnelExitTest::kContinuousNorm);
  ConnectErrorInputs(b, s, *monitor);
  d->monitor = monitor;
  f.e1_norm = &monitor->GetOutputPort("e1_norm");
  f.e2_norm = &monitor->GetOutputPort("e2_norm");
  return f;
}

// The policy's observation: the plant state, or (kFull) state, e, e_dot and t/T.
const OutputPort& AddObservation(DiagramBuilder& b, const DockingScenario& scenario, DockingObservation observation,
                                 const LoopSignals& s, const TrackingError& error) {
  if (observation == DockingObservation::kSeed) return *s.state;
  auto* clock = b.AddSystem<Clock>(1.0 / scenario.horizon, "episode_fraction");
  auto* obs = b.AddSystem<Multiplexer>(std::vector<int>{18, 9, 9, 1}, "observation");
  b.Connect(*s.state, obs->get_input_port(0));
  b.Connect(error.get_e_output_port(), obs->get_input_port(1));
  b.Connect(error.get_e_dot_output_port(), obs->get_input_port(2));
  b.Connect(clock->get_output_port(0), obs->get_input_port(3));
  return obs->get_output_port(0);
}

// The rewards' signals, the intervention integral and the peak correction.
void AddRewardSignals(DiagramBuilder& b, const SafetyLayerPorts& f, const TrackingError& error, DockingDiagram* d) {
  auto* signals = b.AddSystem<DockingRewardSignals>(9, false, "reward_signals");
  b.Connect(error.get_e_output_port(), signals->GetInputPort("e"));
  auto* cost = b.AddSystem<Integrator>(1, "intervention_cost");
  auto* peak = b.AddSystem<RunningMaximumSink>(1, "funnel_input_peak");
  b.Connect(*f.intervention_rate, cost->get_input_port(0));
  b.Connect(*f.correction_norm, peak->get_input_port(0));
  auto* negate = b.AddSystem<Gain>(-1.0, 1, "running_reward");
  b.Connect(cost->get_output_port(0), negate->get_input_port(0));
  b.ExportOutput(signals->GetOutputPort("tracking_reward"), "tracking_reward");
  b.ExportOutput(negate->get_output_port(0), "running_reward");
  d->intervention_cost = cost;
  d->funnel_input_peak = peak;
}

void AddLogger(DiagramBuilder& b, const DockingScenario& scenario, const SafetyLayerPorts& f, const LoopSignals& s,
               DockingDiagram* d) {
  auto* mux = b.AddSystem<Multiplexer>(std::vector<int>{18, 9, 9, 1, 1, 1, 9, 9}, "log_signals");
  auto* logger = b.AddSystem<VectorLogSink>(static_cast<int>(DockingDiagram::LogColumns().size()),
                                            scenario.log_period, "logger");
  b.Connect(s.plant->GetOutputPort("state"), mux->get_input_port(0));
  b.Connect(*f.u, mux->get_input_port(1));
  b.Connect(s.reference->GetOutputPort("y_ref"), mux->get_input_port(2));
  b.Connect(*f.e1_norm, mux->get_input_port(3));
  b.Connect(*f.e2_norm, mux->get_input_port(4));
  b.Connect(*f.activity, mux->get_input_port(5));
  b.Connect(*f.correction, mux->get_input_port(6));
  s.connect_u_rl(mux->get_input_port(7));
  b.Connect(*mux, *logger);
  d->logger = logger;
}

// The ClearanceMonitor on the plant's (true) state: it records its running minimum.
const ClearanceMonitor& AddClearanceRecord(DiagramBuilder& b, std::shared_ptr<const ConfigurationClearance> clearance,
                                           const SatellitePlant& plant) {
  auto* monitor = b.AddSystem<ClearanceMonitor>(std::move(clearance));
  b.Connect(plant.GetOutputPort("state"), monitor->get_input_port(0));
  return *monitor;
}

struct MeasuredSignals {
  const OutputPort* y;
  const OutputPort* y_dot;
  const OutputPort* state;
};

// The plant's y, y_dot and state, or with measurement noise the noisy ones.
MeasuredSignals AddMeasurement(DiagramBuilder& b, const DockingScenario& scenario, const SatellitePlant& plant,
                               DockingDiagram* d) {
  const MeasurementNoise& n = scenario.measurement_noise;
  if (!n.enabled()) return {&plant.GetOutputPort("y"), &plant.GetOutputPort("y_dot"), &plant.GetOutputPort("state")};
  Eigen::VectorXd sigma(18);
  sigma << Eigen::VectorXd::Constant(9, n.y_sigma), Eigen::VectorXd::Constant(9, n.y_dot_sigma);
  auto* noise = b.AddSystem<SampledGaussianNoise>(sigma, n.period, 0, "measurement_noise");
  auto* split = b.AddSystem<Demultiplexer>(std::vector<int>{9, 9}, "measured_y_y_dot");
  b.Connect(plant.GetOutputPort("state"), noise->get_input_port(0));
  b.Connect(noise->get_output_port(0), split->get_input_port(0));
  d->noise = noise;
  return {&split->get_output_port(0), &split->get_output_port(1), &noise->get_output_port(0)};
}

// The combined input as the plant receives it: clipped at input_limit times the RL
// bound, or unchanged (the seed's).
const OutputPort& AddActuators(DiagramBuilder& b, const DockingScenario& scenario, const OutputPort& u) {
  if (!(scenario.input_limit > 0.0)) return u;
  const Eigen::VectorXd bound =
      scenario.input_limit * scenario.action_lower.cwiseAbs().cwiseMax(scenario.action_upper.cwiseAbs());
  auto* actuators = b.AddSystem<Saturation>(-bound, bound, "actuators");
  b.Connect(u, actuators->get_input_port(0));
  return actuators->get_output_port(0);
}

// With measurement noise the filter's |e1|, |e2| are measured ones: a monitor on the
// plant's true output then judges the funnel (and stops the run where the true error
// leaves it); the records and the log read it.
void AddTrueErrorMonitor(DiagramBuilder& b, const DockingScenario& scenario, const LoopSignals& s, SafetyLayerPorts* f,
                         DockingDiagram* d) {
  auto* truth = b.AddSystem<FunnelMonitor>(9, MakeScenarioFunnel(scenario), "true_error_monitor", true);
  b.Connect(s.plant->GetOutputPort("y"), truth->GetInputPort("y"));
  b.Connect(s.plant->GetOutputPort("y_dot"), truth->GetInputPort("y_dot"));
  b.Connect(s.reference->GetOutputPort("y_ref"), truth->GetInputPort("y_ref"));
  b.Connect(s.reference->GetOutputPort("y_ref_dot"), truth->GetInputPort("y_ref_dot"));
  f->e1_norm = &truth->GetOutputPort("e1_norm");
  f->e2_norm = &truth->GetOutputPort("e2_norm");
  d->true_error_monitor = truth;
}

// The loop with the sampled `policy`, or (policy null) with input "u_rl" exported
// and the learning outputs added.
DockingDiagram BuildDocking(const DockingScenario& scenario, std::shared_ptr<const Policy> policy,
                            const DockingLoopOptions& options) {
  ValidateDockingScenario(scenario);
  DockingDiagram d;
  d.scenario = scenario;
  d.options = options;
  d.learning = policy == nullptr;
  std::shared_ptr<SafetyLayer> layer = ChooseLayer(scenario, options);
  const bool guarded = layer->contract().guarded;
  DiagramBuilder b(std::string(d.learning ? "learning_" : "") + (guarded ? "guarded_docking" : "unguarded_docking"));
  auto* plant = b.AddSystem<SatellitePlant>(scenario.plant);
  auto* reference = b.AddSystem<TrajectorySource>(MakeScenarioReference(scenario), "reference");
  const MeasuredSignals measured = AddMeasurement(b, scenario, *plant, &d);
  SampledPolicy* sampled = nullptr;
  if (!d.learning) {
    sampled = b.AddSystem<SampledPolicy>(policy, scenario.policy_period, scenario.action_lower, scenario.action_upper,
                                         0, 0.0, "policy");
  }
  int u_rl_input = -1;
  const LoopSignals s{plant, reference, measured.y, measured.y_dot, measured.state, [&](const InputPort& destination) {
                        if (sampled != nullptr) {
                          b.Connect(sampled->get_output_port(0), destination);
                        } else if (u_rl_input < 0) {
                          u_rl_input = b.ExportInput(destination, "u_rl");
                        } else {
                          b.ConnectInput(u_rl_input, destination);
                        }
                      }};
  SafetyLayerPorts f = AddSafetyLayer(b, *layer, scenario, options, s, &d);
  f.u = &AddActuators(b, scenario, *f.u);
  b.Connect(*f.u, plant->get_input_port(0));
  if (d.noise != nullptr) AddTrueErrorMonitor(b, scenario, s, &f, &d);
  auto* error = b.AddSystem<TrackingError>(9, "tracking_error");
  ConnectErrorInputs(b, s, *error);
  const OutputPort& observation = AddObservation(b, scenario, options.observation, s, *error);
  if (sampled != nullptr) b.Connect(observation, sampled->get_input_port(0));
  if (d.learning) b.ExportOutput(observation, "observation");
  AddRewardSignals(b, f, *error, &d);
  if (scenario.log_period > 0.0) AddLogger(b, scenario, f, s, &d);
  auto* norms = b.AddSystem<Multiplexer>(std::vector<int>{1, 1}, "error_norms");
  auto* peaks = b.AddSystem<RunningMaximumSink>(2, "peaks");
  b.Connect(*f.e1_norm, norms->get_input_port(0));
  b.Connect(*f.e2_norm, norms->get_input_port(1));
  b.Connect(*norms, *peaks);
  if (options.clearance) d.clearance_monitor = &AddClearanceRecord(b, options.clearance, *plant);
  b.ExportOutput(plant->GetOutputPort("state"), "state");
  d.plant = plant;
  d.reference = reference;
  d.policy = sampled;
  d.peaks = peaks;
  d.diagram = b.Build();
  d.layer = std::move(layer);
  return d;
}

}  // namespace

DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy,
                                  DockingLoopOptions options) {
  if (!policy) throw std::invalid_argument("MakeDockingDiagram: the policy is null");
  const int observed = DockingDiagram::ObservationSize(options.observation);
  if (policy->observation_size() != observed || policy->action_size() != 9) {
    throw std::invalid_argument("MakeDockingDiagram: the policy maps " + std::to_string(policy->observation_size()) +
                                " observations to " + std::to_string(policy->action_size()) +
                                " actions; the loop gives " + std::to_string(observed) +
                                " observations (options.observation) and takes 9 actions");
  }
  return BuildDocking(scenario, std::move(policy), options);
}

DockingDiagram MakeLearningDockingDiagram(const DockingScenario& scenario, DockingObservation observation,
                                          FunnelExitTest exit_test, std::shared_ptr<const SafetyFilter> filter,
                                          std::shared_ptr<const ConfigurationClearance> clearance) {
  if (scenario.measurement_noise.enabled()) {
    throw std::invalid_argument("MakeLearningDockingDiagram: the scenario has measurement noise, which learning "
                                "environments do not reseed per episode yet; set measurement_noise's sigmas to 0");
  }
  return BuildDocking(scenario, nullptr,
                      DockingLoopOptions{observation, exit_test, std::move(filter), std::move(clearance)});
}

const char* FunnelExitTestName(FunnelExitTest test) {
  return test == FunnelExitTest::kSampledComponents ? "sampled" : "continuous";
}

int FirstComponentOutside(const Eigen::Ref<const Eigen::VectorXd>& e, double radius) {
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    if (!(std::abs(e[i]) <= radius)) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace safedock
