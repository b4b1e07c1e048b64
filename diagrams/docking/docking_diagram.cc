#include "safedock/diagrams/docking/docking_diagram.h"

#include <stdexcept>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/paper_reference.h"
#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/primitives/constant_vector_source.h"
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
  throw std::invalid_argument("reference '" + scenario.reference +
                              "': planned reference files are not supported yet (only 'paper')");
}

FunnelFunction MakeScenarioFunnel(const DockingScenario& scenario) {
  if (scenario.funnel.kind == FunnelSpec::Kind::kConstant) return FunnelFunction::Constant(scenario.funnel.phi);
  return FunnelFunction::ExponentiallyShrinking(scenario.funnel.r0, scenario.funnel.r_inf, scenario.funnel.c);
}

DockingDiagram MakeDockingDiagram(const DockingScenario& scenario, std::shared_ptr<const Policy> policy) {
  ValidateDockingScenario(scenario);
  if (!policy || policy->observation_size() != 18 || policy->action_size() != 9) {
    throw std::invalid_argument("MakeDockingDiagram: the policy must map the 18 plant states to 9 actions");
  }
  DockingDiagram d;
  DiagramBuilder b(scenario.funnel_enabled ? "guarded_docking" : "unguarded_docking");
  auto* plant = b.AddSystem<SatellitePlant>();
  auto* reference = b.AddSystem<TrajectorySource>(MakeScenarioReference(scenario), "reference");
  auto* sampled = b.AddSystem<SampledPolicy>(policy, scenario.policy_period, scenario.action_lower,
                                             scenario.action_upper, 0, 0.0, "policy");
  auto* filter = b.AddSystem<SafetyFilter>(9, scenario.funnel_enabled, "safety_filter");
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
  b.Connect(plant->GetOutputPort("state"), sampled->get_input_port(0));
  b.Connect(sampled->get_output_port(0), filter->GetInputPort("u_rl"));
  b.Connect(filter->GetOutputPort("u"), plant->get_input_port(0));
  const OutputPort* e1;
  const OutputPort* e2;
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
    d.funnel = funnel;
    d.activation = activation;
  } else {
    auto* monitor = b.AddSystem<FunnelMonitor>(9, MakeScenarioFunnel(scenario), "funnel_monitor");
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
    b.Connect(sampled->get_output_port(0), mux->get_input_port(7));
    b.Connect(*mux, *logger);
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

}  // namespace safedock
