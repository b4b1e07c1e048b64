#include "safedock/systems/control/activity_recorder.h"

namespace safedock {

ActivityRecorder::ActivityRecorder(std::string name) : LeafSystem(std::move(name)) {
  const InputPort& activity = DeclareVectorInputPort("activity", 1);
  record_ = DeclareScratch(DwellTimeActivation::Interventions{});
  DeclarePerStepPublishEvent([this, &activity](const Context& c) {
    auto& r = c.get_scratch<DwellTimeActivation::Interventions>(record_);
    const bool active = activity.Eval(c)[0] > 0.0;
    const bool was_active = r.onsets.size() > r.releases.size();
    if (active && !was_active) r.onsets.push_back(c.get_time());
    if (!active && was_active) r.releases.push_back(c.get_time());
  });
}

const DwellTimeActivation::Interventions& ActivityRecorder::GetInterventions(const Context& context) const {
  ValidateContext(context);
  return context.get_scratch<DwellTimeActivation::Interventions>(record_);
}

}  // namespace safedock
