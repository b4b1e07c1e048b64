// Counts heap allocations (malloc, calloc, realloc and everything operator new
// does through them, including SUNDIALS') while a built diagram is simulated.
#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/controlled_oscillators.h"

namespace safedock {
namespace {

long AllocationsWhile(IntegratorScheme scheme) {
  const auto diagram = test::MakeControlledOscillators();
  SimulatorConfig config;
  config.integrator = scheme;
  Simulator sim(*diagram, nullptr, config);
  sim.get_mutable_context().SetContinuousState(Eigen::VectorXd::Constant(diagram->num_continuous_states(), 0.2));
  sim.AdvanceTo(1.0);  // warm up: initialisation may allocate
  const long steps_before = sim.get_statistics().steps;
  g_allocations = 0;
  g_counting = true;
  sim.AdvanceTo(10.0);
  g_counting = false;
  REQUIRE(sim.get_statistics().steps - steps_before > 100);  // many steps and 180 events were taken
  return g_allocations.load();
}

TEST_CASE("Simulating a built diagram allocates no heap memory per step") {
  // The counter itself works:
  g_allocations = 0;
  g_counting = true;
  g_escape = new double[4];
  g_counting = false;
  delete[] g_escape;
  REQUIRE(g_allocations.load() == 1);

  for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk,
                      IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    CHECK(AllocationsWhile(scheme) == 0);
  }
}

}  // namespace
}  // namespace safedock
