// Counts heap allocations (malloc, calloc, realloc and everything operator new
// does through them, including SUNDIALS') while a built diagram is simulated.
#include <atomic>
#include <cstddef>

#include <catch2/catch.hpp>

#include "safedock/diagrams/simulator.h"
#include "tests/support/controlled_oscillators.h"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
double* volatile g_escape = nullptr;  // keeps the test allocation from being elided
// A place for a debugger's breakpoint: `break OnCountedAllocation` shows who allocates.
extern "C" __attribute__((noinline)) void OnCountedAllocation() { asm volatile(""); }
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    OnCountedAllocation();
  }
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  Count();
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  Count();
  return __libc_realloc(p, n);
}
}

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
                      IntegratorScheme::kRk4}) {
    INFO(to_string(scheme));
    CHECK(AllocationsWhile(scheme) == 0);
  }
}

}  // namespace
}  // namespace safedock
