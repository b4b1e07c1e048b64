#include "safedock/systems/control/funnel_exit.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "safedock/systems/framework/system.h"

namespace safedock {

EventStatus FunnelExitTermination(const System& system, double time, std::string_view which, double value) {
  if (which != "e1" && which != "e2") {
    throw std::invalid_argument("FunnelExitTermination: which must be \"e1\" or \"e2\", got \"" + std::string(which) +
                                "\"");
  }
  std::ostringstream msg;
  msg << "|" << which << "| = " << std::fixed << std::setprecision(4) << value << " >= 1";
  return EventStatus::ReachedTermination(system, msg.str(), FunnelExit{time, std::string(which), value, system.GetSystemPathname()});
}

}  // namespace safedock
