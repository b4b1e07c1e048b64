#include "safedock/diagrams/docking/docking_diagram.h"

#include <cmath>
#include <stdexcept>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/common/trajectories/reference_file.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/docking/paper_reference.h"
#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/docking/docking_reward_signals.h"
#include "safedock/systems/control/tracking_error.h"
#include "safedock/systems/primitives/clock.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/multiplexer.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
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
    for (int i = 1; i <= 9; ++i) c.push_back("u_funnel" + std::to_string(i));
    for (int i = 1; i <= 9; ++i) c.push_back("u_rl" + std::to_string(i));
    return c;
  }();
  return columns;
}

std::shared_ptr<const Trajectory> MakeScenarioReference(const DockingScenario& scenario) {
  if (scenario.reference == "paper") return std::make_shared<PaperReference>();
  return LoadReferenceFile(scenario.reference);  // a planned reference (safedock plan)
}

FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario) {
  if (scenario.funnel.kind == FunnelSpec::Kind::kConstant) return FunnelFunction::Constant(scenario.funnel.phi);
  return FunnelFunction::ExponentiallyShrinking(scenario.funnel.r0, scenario.funnel.r_inf, scenario.funnel.c);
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

namespace {

// The loop with the sampled `policy`, or (policy null) with input "u_rl" exported
// and the learning outputs added.
DockingDiagram BuildDocking(const DockingScenario& scenario, std::shared_ptr<const Policy> policy,
                            DockingObservation observation, FunnelExitTest exit_test) {
  ValidateDockingScenario(scenario);
  const bool learning = policy == nullptr;
  DockingDiagram d;
  DiagramBuilder b(std::string(learning ? "learning_" : "") +
                   (scenario.funnel_enabled ? "guarded_docking" : "unguarded_docking"));
  auto* plant = b.AddSystem<SatellitePlant>();
  auto* reference = b.AddSystem<TrajectorySource>(MakeScenarioReference(scenario), "reference");
  SampledPolicy* sampled = nullptr;
  if (!learning) {
    sampled = b.AddSystem<SampledPolicy>(policy, scenario.policy_period, scenario.action_lower, scenario.action_upper,
                                         0, 0.0, "policy");
  }
  auto* filter = b.AddSystem<SafetyFilter>(9, scenario.funnel_enabled, "safety_filter");
  // Where u_rl comes from: the policy block's output, or the diagram input.
  int u_rl_input = -1;
  const auto connect_u_rl = [&](const InputPort& destination) {
    if (sampled != nullptr) {
      b.Connect(sampled->get_output_port(0), destination);
    } else if (u_rl_input < 0) {
      u_rl_input = b.ExportInput(destination, "u_rl");
    } else {
      b.ConnectInput(u_rl_input, destination);
    }
  };
  // The trajectory log stops the integrator at every sample, so it exists only if asked for.
  const bool logging = scenario.log_period > 0.0;
  Multiplexer* mux = nullptr;
  VectorLogSink* logger = nullptr;
  if (logging) {
    mux = b.AddSystem<Multiplexer>(std::vector<int>{18, 9, 9, 1, 1, 1, 9, 9}, "log_signals");
    logger = b.AddSystem<VectorLogSink>(static_cast<int>(DockingDiagram::LogColumns().size()), scenario.log_period,
                                        "logger");
  }
  auto* norms = b.AddSystem<Multiplexer>(std::vector<int>{1, 1}, "error_norms");
  auto* peaks = b.AddSystem<RunningMaximumSink>(2, "peaks");
  if (sampled != nullptr) b.Connect(plant->GetOutputPort("state"), sampled->get_input_port(0));
  connect_u_rl(filter->GetInputPort("u_rl"));
  b.Connect(filter->GetOutputPort("u"), plant->get_input_port(0));
  const OutputPort* e1;
  const OutputPort* e2;
  const OutputPort* alpha = nullptr;
  const OutputPort* u_funnel = nullptr;
  if (scenario.funnel_enabled) {
    auto* funnel = b.AddSystem<FunnelController>(9, MakeScenarioFunnel(scenario), "funnel_controller");
    auto* activation = b.AddSystem<DwellTimeActivation>(scenario.lambda, scenario.dwell_time, 4096, "activation");
    b.Connect(plant->GetOutputPort("y"), funnel->get_y_input_port());
    b.Connect(plant->GetOutputPort("y_dot"), funnel->get_y_dot_input_port());
    b.Connect(reference->GetOutputPort("y_ref"), funnel->get_y_ref_input_port());
    b.Connect(reference->GetOutputPort("y_ref_dot"), funnel->get_y_ref_dot_input_port());
    b.Connect(funnel->get_e2_norm_output_port(), activation->get_e2_norm_input_port());
    b.Connect(activation->get_alpha_output_port(), filter->GetInputPort("alpha"));
    b.Connect(funnel->get_u_funnel_output_port(), filter->GetInputPort("u_funnel"));
    if (logging) {
      b.Connect(activation->get_alpha_output_port(), mux->get_input_port(5));
      b.Connect(funnel->get_u_funnel_output_port(), mux->get_input_port(6));
    }
    e1 = &funnel->get_e1_norm_output_port();
    e2 = &funnel->get_e2_norm_output_port();
    alpha = &activation->get_alpha_output_port();
    u_funnel = &funnel->get_u_funnel_output_port();
    d.funnel = funnel;
    d.activation = activation;
  } else {
    auto* monitor = b.AddSystem<FunnelMonitor>(9, MakeScenarioFunnel(scenario), "funnel_monitor",
                                               exit_test == FunnelExitTest::kContinuousNorm);
    b.Connect(plant->GetOutputPort("y"), monitor->GetInputPort("y"));
    b.Connect(plant->GetOutputPort("y_dot"), monitor->GetInputPort("y_dot"));
    b.Connect(reference->GetOutputPort("y_ref"), monitor->GetInputPort("y_ref"));
    b.Connect(reference->GetOutputPort("y_ref_dot"), monitor->GetInputPort("y_ref_dot"));
    if (logging) {
      auto* no_alpha = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "no_alpha");
      auto* no_u_funnel = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(9), "no_u_funnel");
      b.Connect(no_alpha->get_output_port(0), mux->get_input_port(5));
      b.Connect(no_u_funnel->get_output_port(0), mux->get_input_port(6));
    }
    e1 = &monitor->GetOutputPort("e1_norm");
    e2 = &monitor->GetOutputPort("e2_norm");
    d.monitor = monitor;
  }
  if (logging) {
    b.Connect(plant->GetOutputPort("state"), mux->get_input_port(0));
    b.Connect(filter->GetOutputPort("u"), mux->get_input_port(1));
    b.Connect(reference->GetOutputPort("y_ref"), mux->get_input_port(2));
    b.Connect(*e1, mux->get_input_port(3));
    b.Connect(*e2, mux->get_input_port(4));
    connect_u_rl(mux->get_input_port(7));
    b.Connect(*mux, *logger);
  }
  if (learning) {
    auto* error = b.AddSystem<TrackingError>(9, "tracking_error");
    b.Connect(plant->GetOutputPort("y"), error->GetInputPort("y"));
    b.Connect(plant->GetOutputPort("y_dot"), error->GetInputPort("y_dot"));
    b.Connect(reference->GetOutputPort("y_ref"), error->GetInputPort("y_ref"));
    b.Connect(reference->GetOutputPort("y_ref_dot"), error->GetInputPort("y_ref_dot"));
    if (observation == DockingObservation::kFull) {
      auto* clock = b.AddSystem<Clock>(1.0 / scenario.horizon, "episode_fraction");
      auto* obs = b.AddSystem<Multiplexer>(std::vector<int>{18, 9, 9, 1}, "observation");
      b.Connect(plant->GetOutputPort("state"), obs->get_input_port(0));
      b.Connect(error->get_e_output_port(), obs->get_input_port(1));
      b.Connect(error->get_e_dot_output_port(), obs->get_input_port(2));
      b.Connect(clock->get_output_port(0), obs->get_input_port(3));
      b.ExportOutput(obs->get_output_port(0), "observation");
    } else {
      b.ExportOutput(plant->GetOutputPort("state"), "observation");
    }
    auto* signals = b.AddSystem<DockingRewardSignals>(9, scenario.funnel_enabled, "reward_signals");
    b.Connect(error->get_e_output_port(), signals->GetInputPort("e"));
    if (scenario.funnel_enabled) {
      b.Connect(*alpha, signals->GetInputPort("alpha"));
      b.Connect(*u_funnel, signals->GetInputPort("u_funnel"));
      connect_u_rl(signals->GetInputPort("u_rl"));
    }
    auto* cost = b.AddSystem<Integrator>(1, "intervention_cost");
    auto* negate = b.AddSystem<Gain>(-1.0, 1, "running_reward");
    auto* funnel_peak = b.AddSystem<RunningMaximumSink>(1, "funnel_input_peak");
    b.Connect(signals->GetOutputPort("intervention_rate"), cost->get_input_port(0));
    b.Connect(cost->get_output_port(0), negate->get_input_port(0));
    b.Connect(signals->GetOutputPort("funnel_input_norm"), funnel_peak->get_input_port(0));
    b.ExportOutput(signals->GetOutputPort("tracking_reward"), "tracking_reward");
    b.ExportOutput(negate->get_output_port(0), "running_reward");
    d.intervention_cost = cost;
    d.funnel_input_peak = funnel_peak;
  }
  b.Connect(*e1, norms->get_input_port(0));
  b.Connect(*e2, norms->get_input_port(1));
  b.Connect(*norms, *peaks);
  b.ExportOutput(plant->GetOutputPort("state"), "state");
  d.plant = plant;
  d.reference = reference;
  d.filter = filter;
  d.policy = sampled;
  d.logger = logger;
  d.peaks = peaks;
  d.diagram = b.Build();
  return d;
}

}  // namespace

DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy) {
  if (!policy || policy->observation_size() != 18 || policy->action_size() != 9) {
    throw std::invalid_argument("MakeDockingDiagram: the policy must map the 18 plant states to 9 actions");
  }
  return BuildDocking(scenario, std::move(policy), DockingObservation::kSeed, FunnelExitTest::kContinuousNorm);
}

DockingDiagram MakeLearningDockingDiagram(const DockingScenario& scenario, DockingObservation observation,
                                          FunnelExitTest exit_test) {
  return BuildDocking(scenario, nullptr, observation, exit_test);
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
