#include "safedock/systems/primitives/integrator.h"

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"

namespace safedock {
namespace {

TEST_CASE("Integrator: x' = u from its initial value, y = x without feedthrough") {
  Integrator x(Eigen::Vector2d(1, -1), "x");
  CHECK_FALSE(x.HasDirectFeedthrough(0, 0));
  Simulator sim(x);
  x.get_input_port(0).FixValue(&sim.get_mutable_context(), Eigen::Vector2d(0.5, 2));
  sim.AdvanceTo(4.0);
  const Eigen::VectorXd& y = x.get_output_port(0).Eval(sim.get_context());
  CHECK(y[0] == Approx(1 + 0.5 * 4).epsilon(1e-12));
  CHECK(y[1] == Approx(-1 + 2 * 4).epsilon(1e-12));
}

}  // namespace
}  // namespace safedock
