#pragma once
/// @file
/// ActivityRecorder: when a safety filter acted, at the resolution of the accepted steps.

#include <string>

#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Records the onsets (activity rises from 0 to > 0) and releases (back to 0) of input
/// "activity" (1) at initialisation and after every accepted step, as the same record
/// DwellTimeActivation keeps for alpha. A filter without events (SafetyFilterBlock)
/// has no exact switching times, so an onset is the first accepted step's end with
/// activity > 0: the times are accurate to one step. Stored in the context's scratch
/// storage; allocates only when the record grows.
class ActivityRecorder final : public LeafSystem {
 public:
  /// A recorder named `name`.
  explicit ActivityRecorder(std::string name = "activity_recorder");
  /// The record in `context` (this block's context).
  const DwellTimeActivation::Interventions& GetInterventions(const Context& context) const;

 private:
  int record_ = -1;
};

}  // namespace safedock
