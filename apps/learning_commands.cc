#include "learning_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "gnuplot.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/pendulum/pendulum_training.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/ppo_trainer.h"

namespace safedock::apps {

namespace fs = std::filesystem;
using rl::DockingTrainingConfig;

namespace detail {

void Print(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

std::string Fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void CheckThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(threads));
}

}  // namespace detail

namespace {

using detail::CheckThreads;
using detail::Fixed;
using detail::Print;

void ApplyFunnel(const std::string& funnel, DockingScenario* scenario) {
  if (funnel == "on") scenario->funnel_enabled = true;
  else if (funnel == "off") scenario->funnel_enabled = false;
  else if (!funnel.empty()) throw std::invalid_argument("--funnel is '" + funnel + "', expected on or off");
}

}  // namespace

DockingTrainingConfig detail::ConfigFrom(const TrainOptions& o) {
  DockingTrainingConfig c = o.config.empty() ? DockingTrainingConfig() : rl::LoadDockingTrainingConfig(o.config);
  ApplyFunnel(o.funnel, &c.scenario);
  if (o.iterations) c.iterations = *o.iterations;
  if (o.seed) c.ppo.seed = *o.seed;
  rl::ValidateDockingTrainingConfig(c);
  return c;
}

int detail::TrainOne(const DockingTrainingConfig& config, const std::string& out_dir, const std::string& resume,
                     int threads, const std::string& label) {
  rl::DockingTrainingRun run(config, out_dir, threads);
  if (!resume.empty()) {
    run.Resume(resume);
    Print(label + "resuming " + resume + " at iteration " + std::to_string(run.trainer().iteration()));
  }
  Print(label + "training " + std::to_string(config.iterations) + " iterations of " +
        std::to_string(config.num_environments * config.steps_per_environment) + " steps, funnel " +
        (config.scenario.funnel_enabled ? "on" : "off") + ", seed " + std::to_string(config.ppo.seed) + ", " +
        std::to_string(threads) + " thread(s), into " + out_dir);
  run.Run([&](const std::string& line) { Print(label + line); });
  return 0;
}

namespace {

using detail::ConfigFrom;
using detail::TrainOne;

}  // namespace

int RunTrain(const TrainOptions& options) {
  CheckThreads(options.threads);
  return TrainOne(ConfigFrom(options), options.out_dir, options.resume, options.threads, "");
}

int RunEvaluate(const EvaluateOptions& options) {
  CheckThreads(options.threads);
  if (options.policy.empty()) throw std::invalid_argument("--policy CHECKPOINT is required");
  if (options.episodes < 1) throw std::invalid_argument("--episodes must be >= 1");
  const rl::Checkpoint checkpoint = rl::Checkpoint::Load(options.policy);
  checkpoint.RequireKind("safedock-docking-training");
  const DockingTrainingConfig config =
      rl::ParseDockingTrainingConfig(checkpoint.Get("config"), options.policy + " [config]", "");
  DockingScenario scenario = ParseDockingScenario(checkpoint.Get("scenario"), options.policy + " [scenario]");
  ApplyFunnel(options.funnel, &scenario);
  if (scenario.log_period <= 0.0) scenario.log_period = 0.1;
  std::istringstream model_text(checkpoint.Get("model"));
  rl::ActorCritic model = rl::ActorCritic::Read(model_text);
  auto task = rl::DockingTask::Make(scenario, config.observation, config.exit_test);
  rl::VectorEnvironment envs([&](int) { return std::make_unique<rl::DockingEnvironment>(task); },
                             std::min(options.episodes, 10), options.threads);
  if (envs.observation_size() != model.observation_size()) {
    throw std::runtime_error(options.policy + ": the policy observes " + std::to_string(model.observation_size()) +
                             " values, the task gives " + std::to_string(envs.observation_size()));
  }
  fs::create_directories(options.out_dir);
  Print("evaluating " + options.policy + " for " + std::to_string(options.episodes) + " episodes, funnel " +
        (scenario.funnel_enabled ? "on" : "off"));
  const auto records = rl::RunEpisodes(model, envs, options.episodes, 0, true, [&](int e, const rl::Environment& env) {
    char name[64];
    std::snprintf(name, sizeof name, "/episode_%03d.csv", e);
    WriteFileAtomically(options.out_dir + name, static_cast<const rl::DockingEnvironment&>(env).GetLogCsv());
  });
  std::ostringstream json;
  json.precision(10);
  int violations = 0;
  double interventions = 0.0, ret = 0.0, peak = 0.0;
  json << "{\n  \"policy\": \"" << options.policy << "\", \"funnel\": " << (scenario.funnel_enabled ? "true" : "false")
       << ", \"trained_iterations\": ";
  {
    std::istringstream learner(checkpoint.Get("learner"));
    std::string word;
    int iteration = 0;
    while (learner >> word) {
      if (word == "iteration") learner >> iteration;
    }
    json << iteration;
  }
  json << ",\n  \"episodes\": [\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& r = records[k];
    json << "    {\"seed\": " << r.seed << ", \"return\": " << r.episode_return << ", \"length\": " << r.length;
    for (const auto& [name, value] : r.metrics) {
      json << ", \"" << name << "\": " << value;
      if (name == "violated") violations += value > 0.5;
      if (name == "interventions") interventions += value;
      if (name == "peak_funnel_input") peak = std::max(peak, value);
    }
    ret += r.episode_return;
    json << "}" << (k + 1 < records.size() ? "," : "") << "\n";
  }
  const double n = static_cast<double>(records.size());
  json << "  ],\n  \"aggregate\": {\"episodes\": " << records.size() << ", \"mean_return\": " << ret / n
       << ", \"violations\": " << violations << ", \"interventions\": " << interventions
       << ", \"peak_funnel_input\": " << peak << "}\n}\n";
  WriteFileAtomically(options.out_dir + "/summary.json", json.str());
  Print("mean return " + Fixed(ret / n, 3) + ", " + std::to_string(violations) + " violation(s), " +
        Fixed(interventions, 0) + " intervention(s); results in " + options.out_dir +
        ": episode_NNN.csv summary.json");
  return 0;
}

int RunValidatePendulum(const std::string& out_dir, std::uint64_t seed, long steps, int threads) {
  CheckThreads(threads);
  if (steps < 4096) throw std::invalid_argument("--steps must be >= 4096 (one iteration), got " + std::to_string(steps));
  const rl::PpoTrainerConfig c = rl::ZooPendulumConfig(seed);
  auto diagram = rl::PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<rl::PendulumEnvironment>(diagram); };
  rl::VectorEnvironment envs(factory, 4, threads);
  rl::VectorRolloutCollector collector(envs, 1024, seed);
  rl::PpoTrainer trainer(c, 3, 1);
  trainer.updater().set_num_threads(threads);
  rl::VectorEnvironment eval_envs(factory, 10, threads);
  fs::create_directories(out_dir);
  std::string csv = "iteration,steps,train_return,eval_return_mean,eval_return_std\n";
  const int iterations = static_cast<int>((steps + 4095) / 4096);
  auto evaluate = [&](double* mean, double* sd) {
    const auto eps = rl::RunEpisodes(trainer.model(), eval_envs, 100, seed + 1000, false);
    double s = 0, s2 = 0;
    for (const auto& e : eps) s += e.episode_return;
    *mean = s / 100.0;
    for (const auto& e : eps) s2 += (e.episode_return - *mean) * (e.episode_return - *mean);
    *sd = std::sqrt(s2 / 100.0);
  };
  double mean = 0, sd = 0;
  evaluate(&mean, &sd);
  csv += "0,0,nan," + FormatDouble(mean) + "," + FormatDouble(sd) + "\n";
  Print("Pendulum-v1 validation: " + std::to_string(iterations) + " iterations of 4096 steps; before training: " +
        Fixed(mean, 1) + " +- " + Fixed(sd, 1));
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= iterations; ++k) {
    const rl::IterationStats s = trainer.RunIteration(collector);
    const bool eval = k % 5 == 0 || k == iterations;
    if (eval) evaluate(&mean, &sd);
    csv += std::to_string(k) + "," + std::to_string(s.total_samples) + "," + FormatDouble(s.mean_return) + "," +
           (eval ? FormatDouble(mean) + "," + FormatDouble(sd) : std::string("nan,nan")) + "\n";
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Print("iteration " + std::to_string(k) + "/" + std::to_string(iterations) + "  steps " +
          std::to_string(s.total_samples) + "  return " + Fixed(s.mean_return, 1) +
          (eval ? "  greedy eval " + Fixed(mean, 1) + " +- " + Fixed(sd, 1) : std::string()) + "  KL " +
          Fixed(s.update.final_kl, 4) + "  " + Fixed(s.total_samples / elapsed, 0) + " steps/s");
  }
  WriteFileAtomically(out_dir + "/pendulum_curve.csv", csv);
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(out_dir + "/pendulum_curve.png") +
                 "\nset datafile separator ','\nset grid\nset key bottom right\nset xlabel 'environment steps'\n"
                 "set ylabel 'episode return'\nset title 'PPO on Pendulum-v1 (published: -172 +- 104 at 100k steps)'\n"
                 "plot " + GnuplotQuote(out_dir + "/pendulum_curve.csv") +
                 " using 2:3 with lines lw 2 title 'training episodes', '' using 2:4:5 with yerrorbars pt 7 "
                 "title 'greedy evaluation (100 episodes, mean +- sd)', -172 with lines dt 2 lw 2 title "
                 "'rl-baselines3-zoo PPO'\n",
             "the Pendulum curve");
  const bool within = std::abs(mean - (-172.0)) <= 104.0;
  Print("after " + std::to_string(trainer.total_samples()) + " steps: " + Fixed(mean, 1) + " +- " + Fixed(sd, 1) +
        " over 100 greedy episodes; rl-baselines3-zoo: -172 +- 104 -> " +
        (within ? "within the published spread" : "OUTSIDE the published spread"));
  Print("results in " + out_dir + ": pendulum_curve.csv pendulum_curve.png");
  return within ? 0 : 3;
}

}  // namespace safedock::apps
