#include "safedock/systems/docking/clearance_monitor.h"

#include <cmath>
#include <limits>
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
  constexpr double kInf = std::numeric_limits<double>::infinity(), kNan = std::numeric_limits<double>::quiet_NaN();
  record_ = DeclareScratch(Record{Clearance{kInf, kInf}, kNan, kNan});
  DeclarePerStepPublishEvent([this, &state](const Context& c) {
    Record& r = c.get_scratch<Record>(record_);
    const Clearance next = clearance_->MinWith(state.Eval(c).head<9>(), r.minimum);
    if (next.to_obstacles < r.minimum.to_obstacles) r.to_obstacles_time = c.get_time();
    if (next.smallest < r.minimum.smallest) r.smallest_time = c.get_time();
    r.minimum = next;
  });
}

const ClearanceMonitor::Record& ClearanceMonitor::GetRecord(const Context& context) const {
  ValidateContext(context);
  return context.get_scratch<Record>(record_);
}

}  // namespace safedock
