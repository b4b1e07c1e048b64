#include "safedock/systems/primitives/demultiplexer.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Demultiplexer splits its input into consecutive pieces") {
  Demultiplexer d({1, 3, 2}, "demux");
  auto c = d.CreateDefaultContext();
  Eigen::VectorXd u(6);
  u << 1, 2, 3, 4, 5, 6;
  d.get_input_port(0).FixValue(c.get(), u);
  CHECK(d.GetOutputPort("y0").Eval(*c) == Eigen::VectorXd::Constant(1, 1));
  CHECK(d.GetOutputPort("y1").Eval(*c) == Eigen::Vector3d(2, 3, 4));
  CHECK(d.GetOutputPort("y2").Eval(*c) == Eigen::Vector2d(5, 6));
}

}  // namespace
}  // namespace safedock
