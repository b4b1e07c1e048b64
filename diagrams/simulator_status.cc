#include "safedock/diagrams/simulator_status.h"

#include <iomanip>
#include <sstream>

namespace safedock {

std::string FormatSimulatorStatus(const SimulatorStatus& status) {
  std::ostringstream out;
  out << std::setprecision(10);
  if (status.reached_time()) {
    out << "reached t = " << status.time << " s";
    return out.str();
  }
  if (status.failed()) {
    out << "failed at t = " << status.time << " s: " << status.message;
    return out.str();
  }
  out << "terminated at t = " << status.time << " s by '" << status.system_path << "' (" << status.event_name << ")";
  if (!status.message.empty()) out << ": " << status.message;
  return out.str();
}

}  // namespace safedock
