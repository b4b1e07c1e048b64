// One 60 s episode of the seed's guarded docking loop with the uniformly random
// policy, per integration method (DOPRI5, the scenario's default, first); and the
// unguarded loop. Reports wall time per
// episode, integrator steps and derivative evaluations per episode.
// Run: build/bench/docking_episode_bench
#include <benchmark/benchmark.h>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/systems/control/uniform_random_policy.h"

namespace safedock {
namespace {

void BM_DockingEpisode(benchmark::State& state) {
  DockingScenario scenario;
  scenario.integrator.integrator = static_cast<IntegratorScheme>(state.range(0));
  scenario.safety_filter = FunnelSwitched(scenario.safety_filter, state.range(1) != 0);
  if (state.range(2) == 0) scenario.log_period = 0.0;  // as in training: no trajectory log
  const DockingDiagram docking = MakeDockingDiagram(
      scenario, std::make_shared<UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper));
  std::uint64_t seed = 0;
  double steps = 0, derivs = 0, simulated = 0;
  for (auto _ : state) {
    const DockingEpisodeResult r = RunDockingEpisode(docking, seed++);
    steps += static_cast<double>(r.steps);
    derivs += static_cast<double>(r.derivative_evaluations);
    simulated += r.end_time;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["steps"] = steps / n;
  state.counters["derivs"] = derivs / n;
  state.counters["sim_s"] = simulated / n;
  state.SetLabel(to_string(scenario.integrator.integrator) + (scenario.safety_filter.guarded() ? ", funnel on" : ", funnel off") +
                 (scenario.log_period > 0.0 ? ", log 0.1 s" : ", no log"));
}
BENCHMARK(BM_DockingEpisode)
    ->Args({static_cast<int>(IntegratorScheme::kDopri5), 1, 1})
    ->Args({static_cast<int>(IntegratorScheme::kDopri5), 1, 0})
    ->Args({static_cast<int>(IntegratorScheme::kDopri5), 0, 1})
    ->Args({static_cast<int>(IntegratorScheme::kCvodeBdf), 1, 1})
    ->Args({static_cast<int>(IntegratorScheme::kCvodeAdams), 1, 1})
    ->Args({static_cast<int>(IntegratorScheme::kArkodeErk), 1, 1})
    ->Args({static_cast<int>(IntegratorScheme::kRk4), 1, 1})
    ->Args({static_cast<int>(IntegratorScheme::kCvodeBdf), 1, 0})
    ->Args({static_cast<int>(IntegratorScheme::kCvodeAdams), 1, 0})
    ->Args({static_cast<int>(IntegratorScheme::kArkodeErk), 1, 0})
    ->Args({static_cast<int>(IntegratorScheme::kCvodeBdf), 0, 1})
    ->Args({static_cast<int>(IntegratorScheme::kArkodeErk), 0, 1})
    ->Unit(benchmark::kMillisecond);

// The diagram's derivative at a state inside the funnel, alpha > 0: the cost of one
// evaluation of all blocks on the path to the plant's input.
void BM_DockingDerivative(benchmark::State& state) {
  DockingScenario scenario;
  const DockingDiagram docking = MakeDockingDiagram(
      scenario, std::make_shared<UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper));
  auto context = docking.diagram->CreateDefaultContext();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(docking.diagram->num_continuous_states());
  x[15] = 0.3;  // theta1_dot: |e2| ~ 0.9 > lambda
  Eigen::VectorXd xdot(x.size());
  for (auto _ : state) {
    x[0] += 1e-12;
    context->SetContinuousState(x);
    docking.diagram->CalcTimeDerivatives(*context, xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
BENCHMARK(BM_DockingDerivative);

}  // namespace
}  // namespace safedock
