#include "safedock/diagrams/docking/safety_filter_layer.h"

#include <stdexcept>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"
#include "safedock/systems/control/activity_recorder.h"
#include "safedock/systems/control/safety_filter.h"
#include "safedock/systems/control/safety_filter_block.h"

namespace safedock {

namespace {

std::shared_ptr<const SafetyFilter> Checked(const std::string& name, std::shared_ptr<const SafetyFilter> filter) {
  if (!filter) throw std::invalid_argument("safety filter '" + name + "': its factory returned no filter");
  if (filter->state_size() != 18 || filter->output_size() != 9 || filter->input_size() != 9) {
    throw std::invalid_argument("MakeDockingDiagram: safety filter '" + filter->name() + "' has sizes (state " +
                                std::to_string(filter->state_size()) + ", output " +
                                std::to_string(filter->output_size()) + ", input " +
                                std::to_string(filter->input_size()) + "), the docking loop needs (18, 9, 9)");
  }
  return filter;
}

}  // namespace

SafetyFilterLayer::SafetyFilterLayer(std::string name, std::shared_ptr<const SafetyFilter> filter,
                                     SafetyContract contract)
    : SafetyLayer(name), filter_(Checked(name, std::move(filter))), contract_(std::move(contract)) {}

SafetyFilterLayer::~SafetyFilterLayer() = default;

SafetyLayerPorts SafetyFilterLayer::DoAddTo(DiagramBuilder& b, const SafetyLayerSignals& s) {
  auto* block = b.AddSystem<SafetyFilterBlock>(filter_, "safety_filter");
  auto* recorder = b.AddSystem<ActivityRecorder>("activity_recorder");
  b.Connect(s.y, block->GetInputPort("y"));
  b.Connect(s.y_dot, block->GetInputPort("y_dot"));
  b.Connect(s.y_ref, block->GetInputPort("y_ref"));
  b.Connect(s.y_ref_dot, block->GetInputPort("y_ref_dot"));
  b.Connect(s.state, block->GetInputPort("state"));
  b.Connect(s.y_ref_ddot, block->GetInputPort("y_ref_ddot"));
  s.connect_u_rl(block->GetInputPort("u_rl"));
  b.Connect(block->GetOutputPort("activity"), recorder->get_input_port(0));
  recorder_ = recorder;
  SafetyLayerPorts p;
  p.u = &block->GetOutputPort("u");
  p.correction = &block->GetOutputPort("correction");
  p.activity = &block->GetOutputPort("activity");
  p.intervention_rate = &block->GetOutputPort("intervention_rate");
  p.correction_norm = p.intervention_rate;
  return p;
}

DwellTimeActivation::Interventions SafetyFilterLayer::GetInterventions(const Diagram& diagram,
                                                                        const Context& root) const {
  if (recorder_ == nullptr) throw std::logic_error("SafetyFilterLayer '" + name() + "': not added to a diagram");
  return recorder_->GetInterventions(diagram.GetSubsystemContext(*recorder_, root));
}

}  // namespace safedock
