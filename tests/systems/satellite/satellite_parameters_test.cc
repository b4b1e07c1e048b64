// Tests of systems/satellite/satellite_parameters.h: defaults from the seed
// paper's Table 1 and the validation of every field.

#include <catch2/catch.hpp>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "safedock/systems/satellite/satellite_parameters.h"

namespace safedock {
namespace {

TEST_CASE("SatelliteParameters defaults are the seed paper's Table 1", "[satellite_parameters]") {
  const SatelliteParameters p;
  CHECK(p.body_mass == 300.0);
  CHECK(p.body_length == 1.0);
  CHECK(p.body_width == 0.5);
  CHECK(p.body_height == 0.5);
  CHECK(p.link1_mass == 1.0);
  CHECK(p.link2_mass == 1.0);
  CHECK(p.link_radius == 0.1);
  CHECK(p.link1_length == 1.0);
  CHECK(p.link2_length == 1.0);
  CHECK(p.shoulder == Eigen::Vector3d(0.4, 0.0, 0.25));
  CHECK_NOTHROW(p.Validate());
}

// The message of the std::invalid_argument thrown by Validate, or "" if none.
std::string ValidationMessage(const SatelliteParameters& p) {
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("Validate rejects each non-positive or non-finite scalar field by name", "[satellite_parameters]") {
  struct Field {
    const char* name;
    std::function<double&(SatelliteParameters&)> ref;
  };
  const std::vector<Field> fields = {
      {"body_mass", [](SatelliteParameters& p) -> double& { return p.body_mass; }},
      {"body_length", [](SatelliteParameters& p) -> double& { return p.body_length; }},
      {"body_width", [](SatelliteParameters& p) -> double& { return p.body_width; }},
      {"body_height", [](SatelliteParameters& p) -> double& { return p.body_height; }},
      {"link1_mass", [](SatelliteParameters& p) -> double& { return p.link1_mass; }},
      {"link2_mass", [](SatelliteParameters& p) -> double& { return p.link2_mass; }},
      {"link_radius", [](SatelliteParameters& p) -> double& { return p.link_radius; }},
      {"link1_length", [](SatelliteParameters& p) -> double& { return p.link1_length; }},
      {"link2_length", [](SatelliteParameters& p) -> double& { return p.link2_length; }},
  };
  const double bad_values[] = {0.0, -1.5, std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  for (const Field& f : fields) {
    for (double bad : bad_values) {
      SatelliteParameters p;
      f.ref(p) = bad;
      const std::string msg = ValidationMessage(p);
      INFO("field " << f.name << " = " << bad << ", message: " << msg);
      CHECK(msg.find(f.name) != std::string::npos);
      // No other field is blamed (body_length vs link1_length etc. are distinct words).
      for (const Field& other : fields) {
        if (std::string(other.name) != f.name) CHECK(msg.find(std::string(" ") + other.name + " ") == std::string::npos);
      }
    }
    // The value is part of the message.
    SatelliteParameters p;
    f.ref(p) = -1.5;
    CHECK(ValidationMessage(p).find("-1.5") != std::string::npos);
    // A small positive value is accepted.
    f.ref(p) = 1e-3;
    CHECK_NOTHROW(p.Validate());
  }
}

TEST_CASE("Validate rejects a non-finite shoulder and accepts any finite one", "[satellite_parameters]") {
  for (int i = 0; i < 3; ++i) {
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      SatelliteParameters p;
      p.shoulder(i) = bad;
      const std::string msg = ValidationMessage(p);
      INFO("component " << i << " message: " << msg);
      CHECK(msg.find("shoulder") != std::string::npos);
    }
  }
  SatelliteParameters p;
  p.shoulder = Eigen::Vector3d(-0.4, 0.2, -0.25);  // any finite point is a valid shoulder
  CHECK_NOTHROW(p.Validate());
}

}  // namespace
}  // namespace safedock
