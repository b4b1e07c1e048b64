#include "safedock/systems/satellite/satellite_parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace safedock {
namespace {

void RequirePositiveFinite(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "SatelliteParameters: " << name << " must be positive and finite, got " << value;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void SatelliteParameters::Validate() const {
  RequirePositiveFinite("body_mass", body_mass);
  RequirePositiveFinite("body_length", body_length);
  RequirePositiveFinite("body_width", body_width);
  RequirePositiveFinite("body_height", body_height);
  RequirePositiveFinite("link1_mass", link1_mass);
  RequirePositiveFinite("link2_mass", link2_mass);
  RequirePositiveFinite("link_radius", link_radius);
  RequirePositiveFinite("link1_length", link1_length);
  RequirePositiveFinite("link2_length", link2_length);
  if (!shoulder.allFinite()) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "SatelliteParameters: shoulder must be finite, got (" << shoulder.x() << ", "
        << shoulder.y() << ", " << shoulder.z() << ")";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace safedock
