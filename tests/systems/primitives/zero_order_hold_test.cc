#include "safedock/systems/primitives/zero_order_hold.h"

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"

namespace safedock {
namespace {

TEST_CASE("ZeroOrderHold samples at offset + k period and holds the sample") {
  ZeroOrderHold h(0.5, 1, 0.25, "zoh");
  CHECK_FALSE(h.HasDirectFeedthrough(0, 0));
  Simulator sim(h);
  Context& c = sim.get_mutable_context();
  h.get_input_port(0).FixValue(&c, Eigen::VectorXd::Constant(1, 3.0));
  sim.AdvanceTo(0.2);
  CHECK(h.get_output_port(0).Eval(sim.get_context())[0] == 0.0);  // before the first sample
  sim.AdvanceTo(0.3);                                             // sampled at 0.25
  CHECK(h.get_output_port(0).Eval(sim.get_context())[0] == 3.0);
  h.get_input_port(0).FixValue(&c, Eigen::VectorXd::Constant(1, -1.0));
  sim.AdvanceTo(0.7);
  CHECK(h.get_output_port(0).Eval(sim.get_context())[0] == 3.0);   // held until 0.75
  sim.AdvanceTo(0.8);
  CHECK(h.get_output_port(0).Eval(sim.get_context())[0] == -1.0);
}

}  // namespace
}  // namespace safedock
