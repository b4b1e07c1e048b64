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

#include "docking_runs.h"
#include "episode_clearance.h"
#include "gnuplot.h"
#include "simulate_command.h"
#include "test_failure.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/output_folder.h"
#include "safedock/common/output_lock.h"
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

// Whether the YAML file at `path` has a top-level key `key` (a line "key:" at column 0).
bool HasTopLevelKey(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return true;
  }
  return false;
}

// Runs `load`; if it fails on a file that looks like the other kind (a scenario given
// to --config, a training config given to --scenario), adds which option takes it.
template <typename Load>
auto WithFileKindHint(const std::string& path, const char* other_key, const std::string& hint, Load&& load) {
  try {
    return load();
  } catch (const std::invalid_argument& e) {
    if (!HasTopLevelKey(path, other_key)) throw;
    throw std::invalid_argument(std::string(e.what()) + " (" + path + " looks like " + hint + ")");
  }
}

}  // namespace

DockingTrainingConfig detail::ConfigFrom(const TrainOptions& o) {
  DockingTrainingConfig c;
  if (!o.config.empty()) {
    c = WithFileKindHint(o.config, "reference", "a docking scenario: pass it with --scenario",
                         [&] { return rl::LoadDockingTrainingConfig(o.config); });
  }
  if (!o.scenario.empty()) {
    c.scenario = WithFileKindHint(o.scenario, "scenario", "a training config: pass it with --config",
                                  [&] { return LoadDockingScenario(o.scenario); });
    c.scenario_file = o.scenario;
  }
  ApplyGuardOptions(o.funnel, "", &c.scenario);
  if (o.iterations) c.iterations = *o.iterations;
  if (o.seed) c.ppo.seed = *o.seed;
  rl::ValidateDockingTrainingConfig(c);
  return c;
}

namespace {

// Whether `dir` holds a checkpoint file anywhere below it.
bool HoldsCheckpoint(const std::string& dir) {
  std::error_code error;
  for (fs::recursive_directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    if (it->path().extension() == ".ckpt" && it->is_regular_file(error)) return true;
  }
  return false;
}

int TrainInto(const DockingTrainingConfig& config, const std::string& out_dir, const std::string& resume, int threads,
              const std::string& label, const rl::ProcessGroup* group) {
  rl::DockingTrainingRun run(config, out_dir, threads, group, MakeScenarioClearance(config.scenario));
  const bool root = group == nullptr || group->is_root();
  auto print = [&](const std::string& line) {
    if (root) Print(label + line);
  };
  if (!resume.empty()) {
    run.Resume(resume);
    const int done = run.trainer().iteration();
    print("resuming " + resume + " at iteration " + std::to_string(done));
    if (done >= config.iterations) {
      print("the run is already complete (iteration " + std::to_string(done) + " of " +
            std::to_string(config.iterations) + "): nothing to train; raise --iterations to continue");
      return 0;
    }
  }
  const int processes = group != nullptr ? group->size() : 1;
  print("training " + std::to_string(config.iterations) + " iterations of " +
        std::to_string(config.num_environments * config.steps_per_environment) + " steps, safety filter " +
        config.scenario.safety_filter.kind + ", seed " + std::to_string(config.ppo.seed) + ", " +
        (processes > 1 ? std::to_string(processes) + " processes x " : std::string()) + std::to_string(threads) +
        " thread(s), into " + out_dir);
  run.Run(print);
  return 0;
}

}  // namespace

int detail::WithRunFolder(const std::string& dir, const std::string& label, const std::function<int()>& body) {
  const OutputLock lock(dir);
  for (const std::string& stale : RemoveStaleTemporaryFiles(dir)) {
    Print(label + "removed " + stale + ", a temporary file left by a run that was killed");
  }
  std::error_code error;
  const bool is_new = !fs::exists(fs::symlink_status(dir, error));
  try {
    return body();
  } catch (...) {
    if (is_new && !HoldsCheckpoint(dir)) fs::remove_all(dir, error);
    throw;
  }
}

int detail::TrainOne(const DockingTrainingConfig& config, const std::string& out_dir, const std::string& resume,
                     int threads, const std::string& label, const rl::ProcessGroup* group) {
  // Rank 0 of the group owns the folder (lock, cleanup); the others write nothing.
  if (group != nullptr && !group->is_root()) return TrainInto(config, out_dir, resume, threads, label, group);
  return WithRunFolder(out_dir, label, [&] { return TrainInto(config, out_dir, resume, threads, label, group); });
}


namespace {

using detail::ConfigFrom;
using detail::TrainOne;

}  // namespace

int RunTrain(const TrainOptions& options, const MpiSession& session) {
  CheckThreads(options.threads);
  const rl::DockingTrainingConfig config = ConfigFrom(options);
  ThrowIfTestFailureRank(session, "train");
  const std::unique_ptr<rl::ProcessGroup> group = WithTestFailure(session, session.WorldGroup());
  return TrainOne(config, options.out_dir, options.resume, options.threads, "", group.get());
}

int RunEvaluate(const EvaluateOptions& options) {
  if (options.policy.empty()) throw std::invalid_argument("--policy CHECKPOINT is required");
  std::error_code error;
  if (!fs::is_regular_file(options.policy, error)) {
    throw std::invalid_argument("--policy '" + options.policy + "' is not a checkpoint file");
  }
  SimulateOptions sim;
  sim.config = options.config;
  sim.policy = options.policy;
  sim.deterministic = options.deterministic;
  sim.funnel = options.funnel;
  sim.filter = options.filter;
  sim.episodes = options.episodes;
  sim.threads = options.threads;
  sim.seed = options.seed;
  sim.figures = false;
  sim.out_dir = options.out_dir;
  return RunSimulate(sim);
}

int RunValidatePendulum(const std::string& out_folder, std::uint64_t seed, long steps, int threads) {
  CheckThreads(threads);
  constexpr long kMaxSteps = 4096L * 1000000L;  // a million iterations (an int counts them)
  if (steps < 4096 || steps > kMaxSteps) {
    throw std::invalid_argument("--steps " + std::to_string(steps) + " is out of range, expected 4096 (one iteration) <= --steps <= " +
                                std::to_string(kMaxSteps));
  }
  const rl::PpoTrainerConfig c = rl::ZooPendulumConfig(seed);
  auto diagram = rl::PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<rl::PendulumEnvironment>(diagram); };
  rl::VectorEnvironment envs(factory, 4, threads);
  rl::VectorRolloutCollector collector(envs, 1024, seed);
  rl::PpoTrainer trainer(c, 3, 1);
  trainer.updater().set_num_threads(threads);
  rl::VectorEnvironment eval_envs(factory, 10, threads);
  OutputFolder out = OutputFolder::Folder(out_folder);  // all results or none
  const std::string& out_dir = out.path();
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
  out.Commit();
  const bool within = std::abs(mean - (-172.0)) <= 104.0;
  Print("after " + std::to_string(trainer.total_samples()) + " steps: " + Fixed(mean, 1) + " +- " + Fixed(sd, 1) +
        " over 100 greedy episodes; rl-baselines3-zoo: -172 +- 104 -> " +
        (within ? "within the published spread" : "OUTSIDE the published spread"));
  Print("results in " + out.final_path() + ": pendulum_curve.csv pendulum_curve.png");
  return within ? 0 : 3;
}

}  // namespace safedock::apps
