#include "safedock/systems/primitives/adder.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Adder sums its inputs") {
  Adder a(3, 2, "sum");
  auto c = a.CreateDefaultContext();
  a.GetInputPort("u0").FixValue(c.get(), Eigen::Vector2d(1, 2));
  a.GetInputPort("u1").FixValue(c.get(), Eigen::Vector2d(10, 20));
  a.GetInputPort("u2").FixValue(c.get(), Eigen::Vector2d(-100, 0.5));
  CHECK(a.GetOutputPort("sum").Eval(*c) == Eigen::Vector2d(-89, 22.5));
  CHECK_THROWS_WITH(Adder(0, 2), Catch::Contains("at least one input"));
}

}  // namespace
}  // namespace safedock
