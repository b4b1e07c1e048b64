#pragma once
/// @file
/// SafetyFilterLayer: a memoryless SafetyFilter as a safety layer of the docking loop.

#include <memory>
#include <string>

#include "safedock/diagrams/docking/safety_layer.h"

namespace safedock {

class ActivityRecorder;
class SafetyFilter;

/// Runs a SafetyFilter (the CBF filter, a user's) in a SafetyFilterBlock named
/// "safety_filter", with an ActivityRecorder "activity_recorder" on its activity:
/// an intervention is an onset of activity > 0. The layer measures no transformed
/// errors, so the loop adds its FunnelMonitor. Throws std::invalid_argument (naming
/// the filter) for a null filter or one whose sizes are not (18, 9, 9).
class SafetyFilterLayer final : public SafetyLayer {
 public:
  /// `filter` registered as `name`, promising `contract`.
  SafetyFilterLayer(std::string name, std::shared_ptr<const SafetyFilter> filter, SafetyContract contract);
  ~SafetyFilterLayer() override;

  SafetyContract contract() const override { return contract_; }
  DwellTimeActivation::Interventions GetInterventions(const Diagram& diagram, const Context& root) const override;

 private:
  SafetyLayerPorts DoAddTo(DiagramBuilder& builder, const SafetyLayerSignals& signals) override;

  std::shared_ptr<const SafetyFilter> filter_;
  SafetyContract contract_;
  const ActivityRecorder* recorder_ = nullptr;
};

}  // namespace safedock
