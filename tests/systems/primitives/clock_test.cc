#include "safedock/systems/primitives/clock.h"

#include <limits>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock {
namespace {

TEST_CASE("Clock: output time = scale * t, no inputs") {
  const Clock seconds;
  CHECK(seconds.get_name() == "clock");
  CHECK(seconds.scale() == 1.0);
  CHECK(seconds.num_input_ports() == 0);
  REQUIRE(seconds.num_output_ports() == 1);
  CHECK(seconds.get_time_output_port().get_name() == "time");
  CHECK(seconds.get_time_output_port().size() == 1);
  CHECK(seconds.num_continuous_states() == 0);
  CHECK(seconds.num_discrete_states() == 0);
  const Clock fraction(1.0 / 8.0, "episode_fraction");  // an episode of T = 8 s
  auto c1 = seconds.CreateDefaultContext();
  auto c2 = fraction.CreateDefaultContext();
  for (double t : {0.0, 0.5, 2.0, 8.0, 13.75}) {
    c1->SetTime(t);
    c2->SetTime(t);
    CHECK(seconds.get_time_output_port().Eval(*c1)[0] == t);
    CHECK(fraction.get_time_output_port().Eval(*c2)[0] == t / 8.0);  // exact: powers of two
  }
  const Clock backwards(-3.0);
  auto c3 = backwards.CreateDefaultContext();
  c3->SetTime(0.25);
  CHECK(backwards.get_output_port(0).Eval(*c3)[0] == -0.75);
}

TEST_CASE("Clock refuses a non-finite scale") {
  CHECK_THROWS_WITH(Clock(std::numeric_limits<double>::quiet_NaN()),
                    Catch::Contains("Clock") && Catch::Contains("finite"));
  CHECK_THROWS_AS(Clock(std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(Clock(-std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST_CASE("Clock in a simulated diagram reads scale * t at the end, and integrates to scale t^2 / 2") {
  constexpr double kScale = 0.3, kEnd = 2.5;
  DiagramBuilder b("clocked");
  auto* clock = b.AddSystem<Clock>(kScale);
  auto* area = b.AddSystem<Integrator>(1, "area");
  b.Connect(*clock, *area);
  b.ExportOutput(clock->get_time_output_port(), "time");
  b.ExportOutput(area->get_output_port(0), "area");
  const std::unique_ptr<Diagram> diagram = b.Build();
  for (auto scheme : {IntegratorScheme::kRk4, IntegratorScheme::kArkodeErk, IntegratorScheme::kDopri5}) {
    SimulatorConfig config;
    config.integrator = scheme;
    config.fixed_step = 0.01;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(kEnd);
    INFO(to_string(scheme));
    CHECK(sim.get_context().get_time() == kEnd);
    CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == kScale * kEnd);
    // Both methods integrate a linear function exactly (up to rounding).
    CHECK(diagram->get_output_port(1).Eval(sim.get_context())[0] == Approx(kScale * kEnd * kEnd / 2).epsilon(1e-12));
  }
}

}  // namespace
}  // namespace safedock
