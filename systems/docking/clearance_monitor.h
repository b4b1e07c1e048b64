#pragma once
/// @file
/// ClearanceMonitor: the chaser's clearance to a scene, as a signal.

#include <memory>
#include <string>

#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/satellite/configuration_clearance.h"

namespace safedock {

/// Input "state" (18: q, q_dot as SatellitePlant's); output "clearance" (2) =
/// (Clearance::to_obstacles, Clearance::smallest) [m] at q. No state; the output
/// depends directly on the input. The docking loop records its running minimum at
/// every accepted integrator step (DockingDiagram::clearance_minima).
class ClearanceMonitor final : public LeafSystem {
 public:
  /// Measures with `clearance` (not null; shared, must be thread-safe). Throws
  /// std::invalid_argument for a null clearance.
  explicit ClearanceMonitor(std::shared_ptr<const ConfigurationClearance> clearance,
                            std::string name = "clearance_monitor");
  /// The scene's distance function.
  const ConfigurationClearance& clearance() const { return *clearance_; }

 private:
  std::shared_ptr<const ConfigurationClearance> clearance_;
};

}  // namespace safedock
