#include "safedock/diagrams/docking/safety_layer.h"

#include <stdexcept>

namespace safedock {

SafetyLayerPorts SafetyLayer::AddTo(DiagramBuilder& builder, const SafetyLayerSignals& signals) {
  if (added_) throw std::logic_error("safety layer '" + name_ + "' was added to a diagram already (one per loop)");
  added_ = true;
  SafetyLayerPorts ports = DoAddTo(builder, signals);
  const std::pair<const OutputPort*, const char*> required[] = {{ports.u, "u"},
                                                                {ports.correction, "correction"},
                                                                {ports.activity, "activity"},
                                                                {ports.intervention_rate, "intervention_rate"},
                                                                {ports.correction_norm, "correction_norm"}};
  for (const auto& [port, what] : required) {
    if (port == nullptr) throw std::logic_error("safety layer '" + name_ + "' returned no '" + what + "' port");
  }
  if ((ports.e1_norm == nullptr) != (ports.e2_norm == nullptr)) {
    throw std::logic_error("safety layer '" + name_ + "' returned one of e1_norm, e2_norm: both or neither");
  }
  return ports;
}

}  // namespace safedock
