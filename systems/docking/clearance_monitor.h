#pragma once
/// @file
/// ClearanceMonitor: the chaser's clearance to a scene, as a signal and as a running minimum.

#include <memory>
#include <string>

#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock {

/// Input "state" (18: q, q_dot as SatellitePlant's); output "clearance" (2) =
/// (Clearance::to_obstacles, Clearance::smallest) [m] at q (no state; direct
/// feedthrough). It also records, at initialisation and after every accepted step,
/// the running minimum of both and when each was seen, in the context's scratch
/// storage (ConfigurationClearance::MinWith: only the work that can lower the minimum
/// is done). The docking loop reads the record (DockingDiagram::MinClearance).
class ClearanceMonitor final : public LeafSystem {
 public:
  /// What has been seen in one context.
  struct Record {
    Clearance minimum;  ///< +inf before the first sample [m]
    double to_obstacles_time = 0.0;  ///< when minimum.to_obstacles was seen [s] (NaN before)
    double smallest_time = 0.0;      ///< when minimum.smallest was seen [s] (NaN before)
  };
  /// Measures with `clearance` (not null; shared, must be thread-safe). Throws
  /// std::invalid_argument for a null clearance.
  explicit ClearanceMonitor(std::shared_ptr<const ConfigurationClearance> clearance,
                            std::string name = "clearance_monitor");
  /// The scene's distance function.
  const ConfigurationClearance& clearance() const { return *clearance_; }
  /// The running minimum recorded in `context` (this block's context).
  const Record& GetRecord(const Context& context) const;

 private:
  std::shared_ptr<const ConfigurationClearance> clearance_;
  int record_ = -1;
};

}  // namespace safedock
