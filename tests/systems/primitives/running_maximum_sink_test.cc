#include "safedock/systems/primitives/running_maximum_sink.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock {
namespace {

// y = (sin t, t) from a clock: the running maximum of sin over [0, 4] is 1 at pi/2
// (to within the step), of t it is the final time.
struct SinAndTime final : LeafSystem {
  SinAndTime() : LeafSystem("sin_and_time") {
    DeclareVectorOutputPort(
        "y", 2, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y << std::sin(c.get_time()), c.get_time(); },
        OutputDependencies::None());
  }
};

TEST_CASE("RunningMaximumSink keeps each element's maximum over the steps and when it occurred") {
  DiagramBuilder b("peaks");
  auto* source = b.AddSystem<SinAndTime>();
  auto* sink = b.AddSystem<RunningMaximumSink>(2, "max");
  auto* one = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1), "one");
  auto* clock = b.AddSystem<Integrator>(1, "clock");
  b.Connect(*one, *clock);
  b.Connect(*source, *sink);
  auto d = b.Build();
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kRk4;
  config.fixed_step = 0.001;
  Simulator sim(*d, nullptr, config);
  sim.AdvanceTo(4.0);
  const auto& r = sink->GetRecord(d->GetSubsystemContext(*sink, sim.get_context()));
  CHECK(r.maximum[0] == Approx(1.0).margin(1e-6));
  CHECK(r.time[0] == Approx(M_PI / 2).margin(1e-3));
  CHECK(r.maximum[1] == Approx(4.0).margin(1e-9));
}

}  // namespace
}  // namespace safedock
