// The learning side of training throughput, for the default docking configuration:
// - BM_DockingCollect: one iteration's collection (67 environments x one 60 s
//   episode = 4020 steps; funnel on/off, 1 and 2 threads), and Pendulum-v1's;
// - BM_DockingVectorStep: 67 docking environments stepped with random actions (the
//   C++ number bench/python_env_bench.py compares DockingVectorEnv with);
// - BM_PpoUpdate: one PPO update (4020 samples, 30 epochs of 128-sample minibatches,
//   [256, 256] tanh policy and value networks, float), 1 and 2 threads;
// - BM_Iteration: one whole training iteration (collect, GAE, update), 2 threads;
// - BM_PolicyInference: one step's policy forward pass over the 67 environments,
//   through Mlp::Forward (one GEMM per layer over the batch) and Mlp::Infer (what
//   acting uses: 16-column blocks, so that a column's action never depends on the batch);
// - BM_Gemm: the update's dominant product (256x256 by 256x128, float) in each
//   kernel set this CPU runs.
// Run: build/bench/learning_bench  (items_per_second = environment steps or samples
// per second; SAFEDOCK_SIMD=generic|x86-64-v3|x86-64-v4 forces a kernel set)
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/nn/dense_kernels.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/gae.h"
#include "safedock/learning/rl/ppo_trainer.h"
#include "safedock/learning/rl/ppo_update.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {
namespace {

constexpr int kEnvironments = 67;  // the default training config: 67 x 60 = 4020 steps
constexpr int kSteps = 60;

// One iteration's collection: 67 environments x one 60-step episode each, with an
// untrained (random-like) Gaussian policy.
void BM_DockingCollect(benchmark::State& state) {
  DockingScenario scenario;
  scenario.safety_filter = FunnelSwitched(scenario.safety_filter, state.range(0) != 0);
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  const int threads = static_cast<int>(state.range(1));
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, kEnvironments, threads);
  VectorRolloutCollector collector(envs, kSteps, 1);
  std::mt19937_64 rng(2);
  ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  Rollout rollout;
  std::uint64_t iteration = 0;
  for (auto _ : state) collector.Collect(model, ++iteration, &rollout);
  state.SetItemsProcessed(state.iterations() * kEnvironments * kSteps);
  state.SetLabel(std::string(scenario.safety_filter.guarded() ? "funnel on" : "funnel off") + ", " + std::to_string(threads) +
                 " thread(s)");
}
BENCHMARK(BM_DockingCollect)
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({0, 1})
    ->Args({0, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The C++ side of bench/python_env_bench.py: the vector environment alone (no
// network), 67 docking environments stepped with the actions
// a_j(step k, environment i) = sin(0.9 k + 1.7 i + 0.3 j) in [-1, 1] (the same in the
// Python bench, so both do the same work), an environment reset in the step its episode ends, as
// DockingVectorEnv does. items_per_second = environment steps per second.
void BM_DockingVectorStep(benchmark::State& state) {
  DockingScenario scenario;
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, kEnvironments,
                         static_cast<int>(state.range(0)));
  std::vector<Eigen::MatrixXd> actions(kSteps, Eigen::MatrixXd(9, kEnvironments));
  for (int k = 0; k < kSteps; ++k) {  // the same formula as bench/python_env_bench.py's
    for (int i = 0; i < kEnvironments; ++i) {
      for (int j = 0; j < 9; ++j) actions[static_cast<std::size_t>(k)](j, i) = std::sin(0.9 * k + 1.7 * i + 0.3 * j);
    }
  }
  const std::vector<char> active(kEnvironments, 1);
  std::vector<char> done(kEnvironments, 0);
  std::vector<std::uint64_t> seeds(kEnvironments, 0);
  Eigen::MatrixXd observations;
  std::vector<StepResult> results;
  envs.ResetAll(seeds, &observations);
  std::size_t step = 0;
  for (auto _ : state) {
    envs.Step(actions[step++ % actions.size()], active, &observations, &results);
    for (int i = 0; i < kEnvironments; ++i) done[static_cast<std::size_t>(i)] = results[static_cast<std::size_t>(i)].done() ? 1 : 0;
    envs.ResetSome(done, seeds, &observations);
  }
  state.SetItemsProcessed(state.iterations() * kEnvironments);
  state.SetLabel(std::to_string(state.range(0)) + " thread(s)");
}
// Wall time, and the CPU time of the whole process (all threads): the second is the
// steadier one on a shared machine.
BENCHMARK(BM_DockingVectorStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DockingVectorStep)->Arg(1)->Arg(2)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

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

// A 4020-sample docking batch (67 x 60) with its GAE advantages and returns.
Rollout DockingBatch(const ActorCritic& model) {
  DockingScenario scenario;
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, kEnvironments, 2);
  VectorRolloutCollector collector(envs, kSteps, 1);
  ActorCritic copy = model;
  Rollout rollout;
  collector.Collect(copy, 1, &rollout);
  const GaeResult gae = ComputeGae(rollout.transitions, 0.9, 1.0);
  for (Eigen::Index j = 0; j < rollout.size(); ++j) {
    rollout.batch.advantages[j] = gae.advantages[static_cast<std::size_t>(j)];
    rollout.batch.returns[j] = gae.returns[static_cast<std::size_t>(j)];
  }
  return rollout;
}

// One PpoUpdater::Update on the default batch, RLlib/seed defaults; arg = threads.
void BM_PpoUpdate(benchmark::State& state) {
  std::mt19937_64 rng(2);
  const ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  const Rollout rollout = DockingBatch(model);
  const PpoUpdateConfig config;
  for (auto _ : state) {
    state.PauseTiming();
    ActorCritic nets = model;
    PpoUpdater updater(nets.policy(), nets.value(), config);
    updater.set_num_threads(static_cast<int>(state.range(0)));
    std::mt19937_64 shuffle(3);
    state.ResumeTiming();
    benchmark::DoNotOptimize(updater.Update(nets.policy(), nets.value(), rollout.batch, shuffle));
  }
  state.SetItemsProcessed(state.iterations() * rollout.size());
  state.SetLabel(std::string(nn::ActiveDenseKernels().name) + ", " + std::to_string(state.range(0)) + " thread(s)");
}
BENCHMARK(BM_PpoUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

// One whole training iteration of the default configuration (funnel on/off), as
// `safedock train` runs it: collect 4020 steps, GAE, update; 2 threads.
void BM_Iteration(benchmark::State& state) {
  DockingScenario scenario;
  scenario.safety_filter = FunnelSwitched(scenario.safety_filter, state.range(0) != 0);
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, kEnvironments, 2);
  VectorRolloutCollector collector(envs, kSteps, 1);
  PpoTrainerConfig config;
  PpoTrainer trainer(config, 37, 9);
  trainer.updater().set_num_threads(2);
  for (auto _ : state) benchmark::DoNotOptimize(trainer.RunIteration(collector));
  state.SetItemsProcessed(state.iterations() * kEnvironments * kSteps);
  state.SetLabel(scenario.safety_filter.guarded() ? "funnel on" : "funnel off");
}
BENCHMARK(BM_Iteration)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

// The policy network [37 -> 256 -> 256 -> 18] over 67 observations: range(0) = 0
// Forward, 1 Infer; items = columns.
void BM_PolicyInference(benchmark::State& state) {
  std::mt19937_64 rng(2);
  ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  ActorCritic::Network& net = model.policy();
  ActorCritic::Network::Matrix x = ActorCritic::Network::Matrix::Constant(37, kEnvironments, 0.3f), y;
  ActorCritic::Network::InferenceWorkspace w;
  const bool infer = state.range(0) != 0;
  for (auto _ : state) {
    if (infer) {
      net.Infer(x, &w, &y);
      benchmark::DoNotOptimize(y.data());
    } else {
      benchmark::DoNotOptimize(net.Forward(x).data());
    }
  }
  state.SetItemsProcessed(state.iterations() * kEnvironments);
  state.SetLabel(infer ? "Infer (16-column blocks)" : "Forward (one GEMM per layer)");
}
BENCHMARK(BM_PolicyInference)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// C = W X for W 256x256, X 256x128 (float) in kernel set `range(0)` of those this
// CPU runs; items = floating-point operations (2 m n k per product).
void BM_Gemm(benchmark::State& state) {
  const std::vector<const nn::DenseKernels*> sets = nn::AvailableDenseKernels();
  if (state.range(0) >= static_cast<long>(sets.size())) {
    state.SkipWithError("kernel set not available on this CPU");
    return;
  }
  const nn::DenseKernels& k = *sets[static_cast<std::size_t>(state.range(0))];
  const int m = 256, n = 128, d = 256;
  std::vector<float> w(static_cast<std::size_t>(m) * d, 0.01f), x(static_cast<std::size_t>(d) * n, 0.02f),
      c(static_cast<std::size_t>(m) * n);
  for (auto _ : state) {
    k.f32.gemm(false, false, m, n, d, w.data(), m, x.data(), d, 0.0f, c.data(), m);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(state.iterations() * 2L * m * n * d);
  state.SetLabel(k.name);
}
BENCHMARK(BM_Gemm)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safedock::rl
