#include "safedock/systems/control/funnel_violation.h"

#include <iomanip>
#include <sstream>

#include "safedock/systems/control/funnel_exit.h"

namespace safedock {

namespace {

const char* CheckedWhich(std::string_view which) {
  if (which == "e1") return "e1";
  if (which == "e2") return "e2";
  throw std::invalid_argument("FunnelViolation: which must be \"e1\" or \"e2\", got \"" + std::string(which) + "\"");
}

std::string Describe(const std::string& system_path, double time, const char* which, double value) {
  std::ostringstream msg;
  msg << "funnel controller '" << system_path << "' left the funnel at t = " << std::setprecision(10) << time
      << ": |" << which << "| = " << std::fixed << std::setprecision(4) << value << " >= 1";
  return msg.str();
}

}  // namespace

FunnelViolation::FunnelViolation(const std::string& system_path, double time, std::string_view which, double value)
    : RecoverableEvaluationError(Describe(system_path, time, CheckedWhich(which), value),
                                 std::make_shared<const Value<FunnelExit>>(
                                     FunnelExit{time, std::string(CheckedWhich(which)), value, system_path})),
      time_(time),
      which_(CheckedWhich(which)),
      value_(value) {}

}  // namespace safedock
