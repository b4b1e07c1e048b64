#include "safedock/learning/pendulum/pendulum_training.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "safedock/common/gnuplot_figure.h"
#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {

PpoTrainerConfig ZooPendulumConfig(std::uint64_t seed) {
  PpoTrainerConfig c;
  c.gamma = 0.9;
  c.lambda = 0.95;
  c.model.hidden = {64, 64};
  c.update.num_epochs = 10;
  c.update.minibatch_size = 256;
  c.update.learning_rate = 1e-3;
  c.update.loss.clip_param = 0.2;
  c.update.loss.kl_coeff = 0.0;
  c.update.loss.vf_clip_param = 1e9;
  c.update.max_grad_norm = 0.5;
  c.seed = seed;
  return c;
}

std::vector<PendulumCurvePoint> RunPendulumValidation(std::uint64_t seed, long steps, int threads,
                                                      const std::function<void(const PendulumCurvePoint&)>& on_point) {
  const PpoTrainerConfig c = ZooPendulumConfig(seed);
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<PendulumEnvironment>(diagram); };
  VectorEnvironment envs(factory, 4, threads);
  VectorRolloutCollector collector(envs, 1024, seed);
  PpoTrainer trainer(c, 3, 1);
  trainer.updater().set_num_threads(threads);
  VectorEnvironment eval_envs(factory, 10, threads);
  auto evaluate = [&](PendulumCurvePoint* p) {
    const auto eps = RunEpisodes(trainer.model(), eval_envs, 100, seed + 1000, false);
    double s = 0, s2 = 0;
    for (const auto& e : eps) s += e.episode_return;
    p->eval_mean = s / 100.0;
    for (const auto& e : eps) s2 += (e.episode_return - p->eval_mean) * (e.episode_return - p->eval_mean);
    p->eval_sd = std::sqrt(s2 / 100.0);
    p->evaluated = true;
  };
  std::vector<PendulumCurvePoint> curve(1);
  evaluate(&curve.back());
  on_point(curve.back());
  const int iterations = static_cast<int>((steps + 4095) / 4096);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= iterations; ++k) {
    const IterationStats s = trainer.RunIteration(collector);
    PendulumCurvePoint p;
    p.iteration = k;
    p.steps = s.total_samples;
    p.train_return = s.mean_return;
    if (k % 5 == 0 || k == iterations) evaluate(&p);
    p.final_kl = s.update.final_kl;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    p.steps_per_second = s.total_samples / elapsed;
    curve.push_back(p);
    on_point(p);
  }
  return curve;
}

void WritePendulumCurveFigure(const std::string& dir) {
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(dir + "/pendulum_curve.png") +
                 "\nset datafile separator ','\nset grid\nset key bottom right\nset xlabel 'environment steps'\n"
                 "set ylabel 'episode return'\nset title 'PPO on Pendulum-v1 (published: -172 +- 104 at 100k steps)'\n"
                 "plot " + GnuplotQuote(dir + "/pendulum_curve.csv") +
                 " using 2:3 with lines lw 2 title 'training episodes', '' using 2:4:5 with yerrorbars pt 7 "
                 "title 'greedy evaluation (100 episodes, mean +- sd)', -172 with lines dt 2 lw 2 title "
                 "'rl-baselines3-zoo PPO'\n",
             "the Pendulum curve");
}

}  // namespace safedock::rl
