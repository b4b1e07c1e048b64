#include "safedock/systems/docking/clearance_monitor.h"

#include <stdexcept>

namespace safedock {

ClearanceMonitor::ClearanceMonitor(std::shared_ptr<const ConfigurationClearance> clearance, std::string name)
    : LeafSystem(std::move(name)), clearance_(std::move(clearance)) {
  if (!clearance_) throw std::invalid_argument("ClearanceMonitor '" + get_name() + "': the clearance is null");
  const InputPort& state = DeclareVectorInputPort("state", 18);
  DeclareVectorOutputPort(
      "clearance", 2,
      [this, &state](const Context& c, Eigen::Ref<Eigen::VectorXd> y) {
        const Clearance d = clearance_->Measure(state.Eval(c).head<9>());
        y << d.to_obstacles, d.smallest;
      },
      OutputDependencies::AllInputs());
}

}  // namespace safedock
