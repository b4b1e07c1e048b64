#include "safedock/systems/satellite/satellite_parameters.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "safedock/common/format.h"

namespace safedock {
namespace {

void RequirePositiveFinite(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw std::invalid_argument(std::string("SatelliteParameters: ") + name + " must be positive and finite, got " +
                                FormatDouble(value));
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
    throw std::invalid_argument("SatelliteParameters: shoulder must be finite, got (" + FormatDouble(shoulder.x()) +
                                ", " + FormatDouble(shoulder.y()) + ", " + FormatDouble(shoulder.z()) + ")");
  }
}

}  // namespace safedock
