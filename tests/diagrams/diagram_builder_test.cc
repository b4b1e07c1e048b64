#include "safedock/diagrams/diagram_builder.h"

#include <catch2/catch.hpp>

#include "safedock/systems/primitives/adder.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/zero_order_hold.h"

namespace safedock {
namespace {

TEST_CASE("Build rejects an unconnected input, naming the system and the port") {
  DiagramBuilder b("d");
  b.AddSystem<Gain>(2.0, 3, "amplifier");
  CHECK_THROWS_WITH(b.Build(), Catch::Contains("input port 'u' of system 'amplifier' is not connected"));
}

TEST_CASE("Connect rejects a size mismatch and a second connection to one input") {
  DiagramBuilder b("d");
  auto* src = b.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1, 2), "source");
  auto* gain = b.AddSystem<Gain>(2.0, 3, "gain");
  CHECK_THROWS_WITH(b.Connect(src->get_output_port(0), gain->get_input_port(0)),
                    Catch::Contains("output port 'y' of system 'source' (size 2)") &&
                        Catch::Contains("input port 'u' of system 'gain' (size 3)"));
  auto* src3 = b.AddSystem<ConstantVectorSource>(Eigen::Vector3d(1, 2, 3), "source3");
  b.Connect(*src3, *gain);
  CHECK_THROWS_WITH(b.Connect(*src3, *gain), Catch::Contains("'gain' is already connected"));
}

TEST_CASE("Build rejects duplicate names") {
  DiagramBuilder b("d");
  b.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1, 2), "twin");
  b.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1, 2), "twin");
  CHECK_THROWS_WITH(b.Build(), Catch::Contains("two systems are called 'twin'"));
}

TEST_CASE("Build rejects an algebraic loop and names the ports of the cycle") {
  DiagramBuilder b("loop");
  auto* g1 = b.AddSystem<Gain>(0.5, 1, "g1");
  auto* g2 = b.AddSystem<Gain>(0.5, 1, "g2");
  auto* sum = b.AddSystem<Adder>(2, 1, "sum");
  auto* src = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "src");
  b.Connect(src->get_output_port(0), sum->get_input_port(0));
  b.Connect(sum->get_output_port(0), g1->get_input_port(0));
  b.Connect(g1->get_output_port(0), g2->get_input_port(0));
  b.Connect(g2->get_output_port(0), sum->get_input_port(1));
  try {
    b.Build();
    FAIL("an algebraic loop was accepted");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("algebraic loop"));
    CHECK_THAT(m, Catch::Contains("output 'y' of 'g1'"));
    CHECK_THAT(m, Catch::Contains("input 'u' of 'g2'"));
    CHECK_THAT(m, Catch::Contains("input 'u1' of 'sum'"));
    CHECK_THAT(m, !Catch::Contains("'src'"));
  }
}

TEST_CASE("A loop through state (an integrator or a hold) is not algebraic") {
  for (int which = 0; which < 2; ++which) {
    DiagramBuilder b("feedback");
    auto* g = b.AddSystem<Gain>(-1.0, 1, "g");
    System* breaker = which == 0 ? static_cast<System*>(b.AddSystem<Integrator>(1, "x"))
                                 : static_cast<System*>(b.AddSystem<ZeroOrderHold>(0.1, 1, 0.0, "zoh"));
    b.Connect(*g, *breaker);
    b.Connect(*breaker, *g);
    auto d = b.Build();
    CHECK(d->num_subsystems() == 2);
    // The breaker comes first in evaluation order: the gain reads it directly.
    CHECK(d->evaluation_order().front() == 1);
  }
}

TEST_CASE("Unnamed systems get unique names from their type, and a built builder is spent") {
  DiagramBuilder b("d");
  auto* a = b.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1, 2));
  auto* c = b.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1, 2));
  CHECK(a->get_name() == "ConstantVectorSource_0");
  CHECK(c->get_name() == "ConstantVectorSource_1");
  auto d = b.Build();
  CHECK(a->GetSystemPathname() == "d/ConstantVectorSource_0");
  CHECK_THROWS_WITH(b.Build(), Catch::Contains("already built"));
}

}  // namespace
}  // namespace safedock
