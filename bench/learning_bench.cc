// Environment steps per second of the docking task (60 s episodes, funnel on and
// off, 1 and 2 threads) and of Pendulum-v1, and one PPO update of the default
// configuration (4020 samples, 30 epochs of 128-sample minibatches, [256, 256]).
// Run: build/bench/learning_bench  (items_per_second = environment steps per second)
#include <benchmark/benchmark.h>

#include <random>

#include "safedock/learning/env/vector_environment.h"
#include "safedock/learning/envs/docking_environment.h"
#include "safedock/learning/envs/pendulum_environment.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/gae.h"
#include "safedock/learning/rl/ppo_update.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {
namespace {

// One iteration's collection: 8 environments x one 60-step episode each, with an
// untrained (random-like) Gaussian policy.
void BM_DockingCollect(benchmark::State& state) {
  DockingScenario scenario;
  scenario.funnel_enabled = state.range(0) != 0;
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  const int threads = static_cast<int>(state.range(1));
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, 8, threads);
  VectorRolloutCollector collector(envs, 60, 1);
  std::mt19937_64 rng(2);
  ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  Rollout rollout;
  std::uint64_t iteration = 0;
  for (auto _ : state) collector.Collect(model, ++iteration, &rollout);
  state.SetItemsProcessed(state.iterations() * 8 * 60);
  state.SetLabel(std::string(scenario.funnel_enabled ? "funnel on" : "funnel off") + ", " + std::to_string(threads) +
                 " thread(s)");
}
BENCHMARK(BM_DockingCollect)->Args({1, 1})->Args({1, 2})->Args({0, 1})->Args({0, 2})->UseRealTime()->Unit(
    benchmark::kMillisecond);

void BM_PendulumCollect(benchmark::State& state) {
  auto diagram = PendulumEnvironment::MakeDiagram();
  VectorEnvironment envs([&](int) { return std::make_unique<PendulumEnvironment>(diagram); }, 4,
                         static_cast<int>(state.range(0)));
  VectorRolloutCollector collector(envs, 1024, 1);
  std::mt19937_64 rng(2);
  ActorCritic model(3, 1, ActorCriticConfig{.hidden = {64, 64}}, rng);
  Rollout rollout;
  std::uint64_t iteration = 0;
  for (auto _ : state) collector.Collect(model, ++iteration, &rollout);
  state.SetItemsProcessed(state.iterations() * 4 * 1024);
}
BENCHMARK(BM_PendulumCollect)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// One PpoUpdater::Update on a 4020-sample docking batch (67 x 60), RLlib/seed defaults.
void BM_PpoUpdate(benchmark::State& state) {
  DockingScenario scenario;
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, 67, 2);
  VectorRolloutCollector collector(envs, 60, 1);
  std::mt19937_64 rng(2);
  ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  Rollout rollout;
  collector.Collect(model, 1, &rollout);
  const GaeResult gae = ComputeGae(rollout.transitions, 0.9, 1.0);
  for (Eigen::Index j = 0; j < rollout.size(); ++j) {
    rollout.batch.advantages[j] = gae.advantages[static_cast<std::size_t>(j)];
    rollout.batch.returns[j] = gae.returns[static_cast<std::size_t>(j)];
  }
  const PpoUpdateConfig config;
  for (auto _ : state) {
    state.PauseTiming();
    ActorCritic nets = model;
    PpoUpdater updater(nets.policy(), nets.value(), config);
    std::mt19937_64 shuffle(3);
    state.ResumeTiming();
    benchmark::DoNotOptimize(updater.Update(nets.policy(), nets.value(), rollout.batch, shuffle));
  }
  state.SetItemsProcessed(state.iterations() * rollout.size());
}
BENCHMARK(BM_PpoUpdate)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
}  // namespace safedock::rl
