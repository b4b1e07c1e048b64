#include "safedock/diagrams/diagram.h"

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/primitives/adder.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/demultiplexer.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/multiplexer.h"
#include "safedock/systems/primitives/multiplier.h"
#include "safedock/systems/primitives/saturation.h"
#include "tests/support/mass_spring_damper.h"

namespace safedock {
namespace {

// A controlled mass-spring-damper: force = -kp * position + 1 (a PD-less spring
// stiffening), built flat or with the plant and gain inside a nested diagram.
std::unique_ptr<Diagram> MakeLoop(bool nested) {
  DiagramBuilder b("loop");
  auto* bias = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "bias");
  auto* sum = b.AddSystem<Adder>(2, 1, "sum");
  const OutputPort* position;
  const InputPort* force;
  if (nested) {
    DiagramBuilder inner("plant_and_gain");
    auto* msd = inner.AddSystem<test::MassSpringDamper>(1.0, 4.0, 0.3);
    auto* gain = inner.AddSystem<Gain>(-2.0, 1, "kp");
    inner.Connect(*msd, *gain);
    inner.ExportInput(msd->get_input_port(0), "force");
    inner.ExportOutput(gain->get_output_port(0), "feedback");
    auto* sub = b.AddSystem(inner.Build());
    position = &sub->get_output_port(0);
    force = &sub->get_input_port(0);
  } else {
    auto* msd = b.AddSystem<test::MassSpringDamper>(1.0, 4.0, 0.3);
    auto* gain = b.AddSystem<Gain>(-2.0, 1, "kp");
    b.Connect(*msd, *gain);
    position = &gain->get_output_port(0);
    force = &msd->get_input_port(0);
  }
  b.Connect(bias->get_output_port(0), sum->get_input_port(0));
  b.Connect(*position, sum->get_input_port(1));
  b.Connect(sum->get_output_port(0), *force);
  b.ExportOutput(*position, "feedback");
  return b.Build();
}

TEST_CASE("A nested diagram simulates exactly like its flat twin") {
  auto flat = MakeLoop(false);
  auto nested = MakeLoop(true);
  REQUIRE(flat->num_continuous_states() == 2);
  REQUIRE(nested->num_continuous_states() == 2);
  Simulator a(*flat), b(*nested);
  a.get_mutable_context().SetContinuousState(Eigen::Vector2d(0.3, -0.2));
  b.get_mutable_context().SetContinuousState(Eigen::Vector2d(0.3, -0.2));
  a.AdvanceTo(5.0);
  b.AdvanceTo(5.0);
  // Same equations evaluated in the same order: bit-identical.
  CHECK(a.get_context().get_continuous_state_vector() == b.get_context().get_continuous_state_vector());
  CHECK(flat->get_output_port(0).Eval(a.get_context()) == nested->get_output_port(0).Eval(b.get_context()));
  // And the equilibrium of m x'' + c x' + (k + 2) x = 1 is approached: x -> 1/6.
  a.AdvanceTo(60.0);
  CHECK(a.get_context().get_continuous_state_vector()[0] == Approx(1.0 / 6.0).epsilon(1e-4));
}

TEST_CASE("Subsystem contexts are found by system, also inside nested diagrams") {
  auto nested = MakeLoop(true);
  auto context = nested->CreateDefaultContext();
  const auto& inner = dynamic_cast<const Diagram&>(nested->GetSubsystemByName("plant_and_gain"));
  const System& msd = inner.GetSubsystemByName("mass_spring_damper");
  nested->GetMutableSubsystemContext(msd, context.get()).SetContinuousState(Eigen::Vector2d(7, 8));
  CHECK(context->get_continuous_state_vector() == Eigen::Vector2d(7, 8));
  CHECK(msd.GetSystemPathname() == "loop/plant_and_gain/mass_spring_damper");
  CHECK_THROWS_WITH(nested->GetSubsystemByName("nope"), Catch::Contains("'bias', 'sum', 'plant_and_gain'"));
}

TEST_CASE("A diagram's direct feedthrough follows its internal paths") {
  DiagramBuilder b("d");
  auto* g = b.AddSystem<Gain>(3.0, 1, "g");
  auto* x = b.AddSystem<Integrator>(1, "x");
  b.ExportInput(g->get_input_port(0), "u_direct");
  b.ExportInput(x->get_input_port(0), "u_state");
  b.ExportOutput(g->get_output_port(0), "y_direct");
  b.ExportOutput(x->get_output_port(0), "y_state");
  auto d = b.Build();
  CHECK(d->HasDirectFeedthrough(0, 0));
  CHECK_FALSE(d->HasDirectFeedthrough(1, 0));
  CHECK_FALSE(d->HasDirectFeedthrough(0, 1));
  CHECK_FALSE(d->HasDirectFeedthrough(1, 1));
  auto context = d->CreateDefaultContext();
  d->get_input_port(0).FixValue(context.get(), Eigen::VectorXd::Constant(1, 2.0));
  CHECK(d->get_output_port(0).Eval(*context)[0] == 6.0);
}

TEST_CASE("Primitives compute what their names say") {
  DiagramBuilder b("prims");
  auto* a = b.AddSystem<ConstantVectorSource>(Eigen::Vector3d(1, -2, 3), "a");
  auto* s = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Constant(1, -0.5), "s");
  auto* mul = b.AddSystem(Multiplier::ScalarTimesVector(3, "mul"));
  auto* ew = b.AddSystem<Multiplier>(2, 3, "ew");
  auto* sat = b.AddSystem<Saturation>(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 0.5, 2), "sat");
  auto* mux = b.AddSystem<Multiplexer>(std::vector<int>{3, 1}, "mux");
  auto* demux = b.AddSystem<Demultiplexer>(std::vector<int>{1, 3}, "demux");
  b.Connect(s->get_output_port(0), mul->get_input_port(0));
  b.Connect(a->get_output_port(0), mul->get_input_port(1));
  b.Connect(a->get_output_port(0), ew->get_input_port(0));
  b.Connect(mul->get_output_port(0), ew->get_input_port(1));
  b.Connect(ew->get_output_port(0), sat->get_input_port(0));
  b.Connect(sat->get_output_port(0), mux->get_input_port(0));
  b.Connect(s->get_output_port(0), mux->get_input_port(1));
  b.Connect(*mux, *demux);
  b.ExportOutput(demux->get_output_port(0), "first");
  b.ExportOutput(demux->get_output_port(1), "rest");
  auto d = b.Build();
  auto c = d->CreateDefaultContext();
  // a .* (-0.5 a) = (-0.5, -2, -4.5); saturated to (-0.5, -1, -1); mux (.., -0.5).
  CHECK(d->get_output_port(0).Eval(*c)[0] == -0.5);
  CHECK(d->get_output_port(1).Eval(*c) == Eigen::Vector3d(-1, -1, -0.5));
}

TEST_CASE("GetGraphvizString draws every block and connection") {
  auto nested = MakeLoop(true);
  const std::string dot = nested->GetGraphvizString();
  CHECK_THAT(dot, Catch::StartsWith("digraph"));
  CHECK_THAT(dot, Catch::Contains("cluster_s_2"));  // the nested diagram
  CHECK_THAT(dot, Catch::Contains("mass_spring_damper"));
  CHECK_THAT(dot, Catch::Contains("s_0:y0 -> s_1:u0"));  // bias -> sum
  CHECK_THAT(dot, Catch::Contains("s_1:y0 -> s_2_u0"));  // sum -> nested input
}

}  // namespace
}  // namespace safedock
