#pragma once
/// @file
/// FunnelExit: where a funnel block saw the tracking error leave its funnel, the
/// payload of the termination its witness requests.

#include <string>
#include <string_view>

#include "safedock/systems/framework/event_status.h"

namespace safedock {

/// A funnel exit located by a witness of FunnelController or FunnelMonitor. Carried
/// by the termination status: SimulatorStatus::maybe_get_payload<FunnelExit>().
struct FunnelExit {
  double time = 0.0;  ///< simulation time of the exit [s]
  std::string which;  ///< the transformed error that left: "e1" or "e2"
  /// Its Euclidean norm |e1| or |e2| there (dimensionless; 1 up to the witness
  /// tolerance).
  double value = 0.0;
  /// The pathname of the block that saw it (empty where a status names it instead).
  std::string source;
};

/// The status a funnel block `system`'s witness handler returns at an exit of
/// `which` ("e1" or "e2"; anything else throws std::invalid_argument) with norm
/// `value` at `time` [s]: a termination with message "|e1| = 1.0000 >= 1" and a
/// FunnelExit payload.
EventStatus FunnelExitTermination(const System& system, double time, std::string_view which, double value);

}  // namespace safedock
