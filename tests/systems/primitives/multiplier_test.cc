#include "safedock/systems/primitives/multiplier.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Multiplier: element-wise product, and scalar times vector") {
  Multiplier m(2, 3, "m");
  auto c = m.CreateDefaultContext();
  m.get_input_port(0).FixValue(c.get(), Eigen::Vector3d(1, 2, 3));
  m.get_input_port(1).FixValue(c.get(), Eigen::Vector3d(-1, 0.5, 2));
  CHECK(m.get_output_port(0).Eval(*c) == Eigen::Vector3d(-1, 1, 6));
  auto s = Multiplier::ScalarTimesVector(2, "s");
  auto d = s->CreateDefaultContext();
  s->GetInputPort("scalar").FixValue(d.get(), Eigen::VectorXd::Constant(1, -3.0));
  s->GetInputPort("vector").FixValue(d.get(), Eigen::Vector2d(1, -2));
  CHECK(s->GetOutputPort("product").Eval(*d) == Eigen::Vector2d(-3, 6));
  CHECK(s->mode() == Multiplier::Mode::kScalarTimesVector);
}

}  // namespace
}  // namespace safedock
