// Cost of the framework itself: one derivative evaluation of a 10-block diagram and
// one simulator step, per integration method. Run: build/bench/simulator_bench
#include <benchmark/benchmark.h>

#include "safedock/diagrams/simulator.h"
#include "tests/support/controlled_oscillators.h"

namespace safedock {
namespace {

// CalcTimeDerivatives of the 10-block diagram after a state change (so that every
// output on the path is recomputed, as inside an integrator).
void BM_DerivativeEvaluation10Blocks(benchmark::State& state) {
  const auto diagram = test::MakeControlledOscillators();
  auto context = diagram->CreateDefaultContext();
  Eigen::VectorXd x = Eigen::VectorXd::Constant(diagram->num_continuous_states(), 0.1);
  Eigen::VectorXd xdot(x.size());
  for (auto _ : state) {
    x[0] += 1e-12;
    context->SetContinuousState(x);
    diagram->CalcTimeDerivatives(*context, xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
BENCHMARK(BM_DerivativeEvaluation10Blocks);

// Simulated seconds per AdvanceTo; reports time per step and per derivative evaluation.
void BM_SimulatorSteps(benchmark::State& state) {
  const auto scheme = static_cast<IntegratorScheme>(state.range(0));
  const auto diagram = test::MakeControlledOscillators();
  SimulatorConfig config;
  config.integrator = scheme;
  config.fixed_step = 1e-3;
  Simulator sim(*diagram, nullptr, config);
  sim.get_mutable_context().SetContinuousState(Eigen::VectorXd::Constant(diagram->num_continuous_states(), 0.2));
  sim.Initialize();
  double t = 0.0;
  long steps0 = 0, evals0 = 0;
  for (auto _ : state) {
    t += 1.0;
    sim.AdvanceTo(t);
  }
  const SimulatorStatistics s = sim.get_statistics();
  state.counters["steps"] = benchmark::Counter(static_cast<double>(s.steps - steps0), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["derivs"] = benchmark::Counter(static_cast<double>(s.derivative_evaluations - evals0), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(to_string(scheme) + ", 1 simulated s per iteration, 20 hold events/s");
}
BENCHMARK(BM_SimulatorSteps)
    ->Arg(static_cast<int>(IntegratorScheme::kCvodeBdf))
    ->Arg(static_cast<int>(IntegratorScheme::kCvodeAdams))
    ->Arg(static_cast<int>(IntegratorScheme::kArkodeErk))
    ->Arg(static_cast<int>(IntegratorScheme::kRk4))
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safedock
