#include "safedock/systems/primitives/saturation.h"

#include <limits>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Saturation clamps each element to its limits") {
  const double inf = std::numeric_limits<double>::infinity();
  Saturation s(Eigen::Vector3d(-1, 0, -inf), Eigen::Vector3d(1, 0.5, 2), "sat");
  auto c = s.CreateDefaultContext();
  s.get_input_port(0).FixValue(c.get(), Eigen::Vector3d(-3, 0.25, -1e9));
  CHECK(s.get_output_port(0).Eval(*c) == Eigen::Vector3d(-1, 0.25, -1e9));
  s.get_input_port(0).FixValue(c.get(), Eigen::Vector3d(3, 7, 5));
  CHECK(s.get_output_port(0).Eval(*c) == Eigen::Vector3d(1, 0.5, 2));
  CHECK_THROWS_WITH(Saturation(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)), Catch::Contains("element 0"));
}

}  // namespace
}  // namespace safedock
