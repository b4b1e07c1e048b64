#include "safedock/systems/primitives/multiplexer.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Multiplexer concatenates its inputs in order") {
  Multiplexer m({2, 1, 3}, "mux");
  auto c = m.CreateDefaultContext();
  m.get_input_port(0).FixValue(c.get(), Eigen::Vector2d(1, 2));
  m.get_input_port(1).FixValue(c.get(), Eigen::VectorXd::Constant(1, 3));
  m.get_input_port(2).FixValue(c.get(), Eigen::Vector3d(4, 5, 6));
  Eigen::VectorXd expected(6);
  expected << 1, 2, 3, 4, 5, 6;
  CHECK(m.get_output_port(0).Eval(*c) == expected);
}

}  // namespace
}  // namespace safedock
