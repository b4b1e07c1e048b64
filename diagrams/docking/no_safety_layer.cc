#include "safedock/diagrams/docking/no_safety_layer.h"

#include <memory>
#include <string>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/gain.h"

namespace safedock {

namespace {

// A pass-through, u = u_rl, and constant zeros for the layer's other ports (cheaper
// than a SafetyFilterBlock computing the same zeros at every evaluation: training's
// pure-RL arm runs thousands of short episodes).
class NoSafetyLayer final : public SafetyLayer {
 public:
  NoSafetyLayer() : SafetyLayer(kNoSafetyFilterName) {}

  SafetyContract contract() const override {
    SafetyContract c;
    c.guarded = false;
    c.assumptions = "none: nothing is guaranteed";
    c.intervention = "never";
    return c;
  }

  DwellTimeActivation::Interventions GetInterventions(const Diagram&, const Context&) const override { return {}; }

 private:
  SafetyLayerPorts DoAddTo(DiagramBuilder& b, const SafetyLayerSignals& s) override {
    auto* pass = b.AddSystem<Gain>(1.0, 9, "safety_filter");
    auto* zero_activity = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "no_activity");
    auto* zero_correction = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(9), "no_correction");
    s.connect_u_rl(pass->get_input_port(0));
    SafetyLayerPorts p;
    p.u = &pass->get_output_port(0);
    p.correction = &zero_correction->get_output_port(0);
    p.activity = &zero_activity->get_output_port(0);
    p.intervention_rate = p.activity;
    p.correction_norm = p.activity;
    return p;
  }
};

}  // namespace

void RegisterNoSafetyLayer(SafetyLayerRegistry& registry) {
  registry.Add({kNoSafetyFilterName, "unguarded: u = u_rl (the paper's pure RL)", {},
                [](const DockingScenario&, const SafetyFilterValues&) { return std::make_unique<NoSafetyLayer>(); }});
}

}  // namespace safedock
