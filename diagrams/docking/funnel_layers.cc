#include "safedock/diagrams/docking/funnel_layers.h"

#include <memory>
#include <string>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_blend.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/primitives/constant_vector_source.h"

namespace safedock {

namespace {

// The funnel controller, weighted by the dwell-time activation (`dwell`) or always on.
class FunnelLayer final : public SafetyLayer {
 public:
  FunnelLayer(std::string name, bool dwell) : SafetyLayer(std::move(name)), dwell_(dwell) {}

  SafetyContract contract() const override {
    SafetyContract c;
    c.bounds_e1 = true;
    c.bounds_e2 = true;
    c.singular_at_boundary = true;
    c.model_free = true;
    c.assumptions = "the nominal model (the funnel theorem's high-gain property), exact measurements of y and y_dot, "
                    "unsaturated inputs, an initial error inside the funnel";
    c.intervention = dwell_ ? "an onset of the activation alpha > 0 (|e2| reached lambda)"
                            : "the controller is on from t = 0: one intervention per episode";
    return c;
  }

  DwellTimeActivation::Interventions GetInterventions(const Diagram& diagram, const Context& root) const override {
    if (activation_ != nullptr) return activation_->GetInterventions(diagram.GetSubsystemContext(*activation_, root));
    DwellTimeActivation::Interventions always;
    always.onsets.push_back(0.0);  // on from the start: one intervention
    return always;
  }

 private:
  SafetyLayerPorts DoAddTo(DiagramBuilder& b, const SafetyLayerSignals& s) override {
    auto* funnel = b.AddSystem<FunnelController>(9, FunnelFromSpec(s.scenario.funnel), "funnel_controller");
    auto* blend = b.AddSystem<FunnelBlend>(9, "safety_filter");
    b.Connect(s.y, funnel->GetInputPort("y"));
    b.Connect(s.y_dot, funnel->GetInputPort("y_dot"));
    b.Connect(s.y_ref, funnel->GetInputPort("y_ref"));
    b.Connect(s.y_ref_dot, funnel->GetInputPort("y_ref_dot"));
    const OutputPort* alpha = nullptr;
    if (dwell_) {
      activation_ = b.AddSystem<DwellTimeActivation>(s.scenario.lambda, s.scenario.dwell_time, 4096, "activation");
      b.Connect(funnel->get_e2_norm_output_port(), activation_->get_e2_norm_input_port());
      alpha = &activation_->get_alpha_output_port();
    } else {
      alpha = &b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "always_on")->get_output_port(0);
    }
    b.Connect(*alpha, blend->GetInputPort("alpha"));
    b.Connect(funnel->get_u_funnel_output_port(), blend->GetInputPort("u_funnel"));
    s.connect_u_rl(blend->GetInputPort("u_rl"));
    SafetyLayerPorts p;
    p.u = &blend->GetOutputPort("u");
    p.correction = &blend->GetOutputPort("correction");
    p.activity = alpha;
    p.intervention_rate = &blend->GetOutputPort("intervention_rate");
    p.correction_norm = &blend->GetOutputPort("correction_norm");
    p.e1_norm = &funnel->get_e1_norm_output_port();
    p.e2_norm = &funnel->get_e2_norm_output_port();
    return p;
  }

  bool dwell_;
  const DwellTimeActivation* activation_ = nullptr;
};

SafetyLayerRegistry::Factory Maker(const char* name, bool dwell) {
  return [name, dwell](const DockingScenario&, const SafetyFilterValues&) {
    return std::make_unique<FunnelLayer>(name, dwell);
  };
}

}  // namespace

void RegisterFunnelLayers(SafetyLayerRegistry& registry) {
  registry.Add({kDwellTimeFunnelName,
                "the paper's: the funnel controller, switched on by the dwell-time activation (|e2| >= lambda)",
                {},
                Maker(kDwellTimeFunnelName, true)});
  registry.Add({kFunnelAlwaysOnName, "the funnel controller always on (alpha = 1)", {},
                Maker(kFunnelAlwaysOnName, false)});
}

}  // namespace safedock
