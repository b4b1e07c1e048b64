#include "safedock/systems/primitives/gain.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Gain multiplies element-wise, with one gain or one per element") {
  Gain scalar(-2.5, 2, "g");
  auto c = scalar.CreateDefaultContext();
  scalar.get_input_port(0).FixValue(c.get(), Eigen::Vector2d(2, -4));
  CHECK(scalar.get_output_port(0).Eval(*c) == Eigen::Vector2d(-5, 10));
  CHECK(scalar.HasDirectFeedthrough(0, 0));
  Gain vector(Eigen::Vector3d(1, 0, -1), "k");
  auto d = vector.CreateDefaultContext();
  vector.get_input_port(0).FixValue(d.get(), Eigen::Vector3d(7, 8, 9));
  CHECK(vector.get_output_port(0).Eval(*d) == Eigen::Vector3d(7, 0, -9));
}

}  // namespace
}  // namespace safedock
