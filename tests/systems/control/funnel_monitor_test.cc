#include "safedock/systems/control/funnel_monitor.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_violation.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock {
namespace {

TEST_CASE("FunnelMonitor computes e, |e1| and |e2| as the funnel controller defines them") {
  FunnelMonitor monitor(2, FunnelFunction::Constant(2.0));
  auto c = monitor.CreateDefaultContext();
  monitor.GetInputPort("y").FixValue(c.get(), Eigen::Vector2d(0.1, -0.2));
  monitor.GetInputPort("y_ref").FixValue(c.get(), Eigen::Vector2d(0.0, 0.0));
  monitor.GetInputPort("y_dot").FixValue(c.get(), Eigen::Vector2d(0.3, 0.0));
  monitor.GetInputPort("y_ref_dot").FixValue(c.get(), Eigen::Vector2d(0.1, 0.1));
  const double e1 = 2.0 * std::sqrt(0.1 * 0.1 + 0.2 * 0.2);
  const double g = 1.0 / (1.0 - e1 * e1);
  const Eigen::Vector2d e2(2.0 * 0.2 + g * 0.2, 2.0 * -0.1 + g * -0.4);
  CHECK(monitor.GetOutputPort("e").Eval(*c) == Eigen::Vector2d(0.1, -0.2));
  CHECK(monitor.GetOutputPort("e1_norm").Eval(*c)[0] == Approx(e1).epsilon(1e-14));
  CHECK(monitor.GetOutputPort("e2_norm").Eval(*c)[0] == Approx(e2.norm()).epsilon(1e-14));
  monitor.GetInputPort("y").FixValue(c.get(), Eigen::Vector2d(0.6, 0.0));  // |e1| = 1.2
  CHECK_THROWS_AS(monitor.GetOutputPort("e1_norm").Eval(*c), FunnelViolation);
}

// y = t (an integrator of 1) watched against the constant funnel phi = 1/2: |e1| =
// t/2 reaches 1 at t = 2.
std::unique_ptr<Diagram> RampWatchedBy(bool stop_at_exit) {
  DiagramBuilder b("watch");
  auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
  auto* zero = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "zero");
  auto* clock = b.AddSystem<Integrator>(1, "clock");
  auto* monitor = b.AddSystem<FunnelMonitor>(1, FunnelFunction::Constant(0.5), "funnel_monitor", stop_at_exit);
  b.Connect(*one, *clock);
  b.Connect(clock->get_output_port(0), monitor->GetInputPort("y"));
  b.Connect(one->get_output_port(0), monitor->GetInputPort("y_dot"));
  b.Connect(zero->get_output_port(0), monitor->GetInputPort("y_ref"));
  b.Connect(zero->get_output_port(0), monitor->GetInputPort("y_ref_dot"));
  return b.Build();
}

TEST_CASE("FunnelMonitor: its witness ends a simulation at the exit with a FunnelExit") {
  for (IntegratorScheme scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                                  IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    const auto d = RampWatchedBy(true);
    SimulatorConfig config;
    config.integrator = scheme;
    config.rtol = 1e-10;
    config.atol = 1e-12;
    config.fixed_step = 1e-2;
    Simulator sim(*d, nullptr, config);
    const SimulatorStatus status = sim.AdvanceTo(5.0);
    INFO(FormatSimulatorStatus(status));
    REQUIRE(status.terminated());
    CHECK(status.time == Approx(2.0).margin(1e-7));
    CHECK(sim.get_context().get_time() == status.time);
    CHECK(status.system_path == "watch/funnel_monitor");
    CHECK(status.event_name == "funnel_e1");
    CHECK(status.message == "|e1| = 1.0000 >= 1");
    const FunnelExit* exit = status.maybe_get_payload<FunnelExit>();
    REQUIRE(exit != nullptr);
    CHECK(exit->which == "e1");
    CHECK(exit->time == status.time);
    CHECK(exit->value == Approx(1.0).margin(1e-6));
  }
}

TEST_CASE("FunnelMonitor: without stop_at_exit the error leaves and the run goes on") {
  const auto d = RampWatchedBy(false);
  Simulator sim(*d);
  const SimulatorStatus status = sim.AdvanceTo(5.0);
  CHECK(status.reached_time());
  CHECK(status.time == 5.0);
}

}  // namespace
}  // namespace safedock
