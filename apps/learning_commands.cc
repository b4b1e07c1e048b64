#include "learning_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cli.h"
#include "docking_runs.h"
#include "episode_clearance.h"
#include "simulate_command.h"
#include "test_failure.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/input_file.h"
#include "safedock/common/output_folder.h"
#include "safedock/common/output_lock.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/docking/experiment_aggregation.h"
#include "safedock/learning/pendulum/pendulum_training.h"
#include "safedock/learning/rl/checkpoint.h"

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
  if (threads < 1) throw UsageError("--threads must be >= 1, got " + std::to_string(threads));
}

}  // namespace detail

namespace {

using detail::CheckThreads;
using detail::Fixed;
using detail::Print;

// Whether the YAML file at `path` has a top-level key `key` (a line "key:" at column 0).
bool HasTopLevelKey(const std::string& path, const std::string& key) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return false;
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
                                  [&] { return LoadScenarioFile(o.scenario); });
    c.scenario_file = o.scenario;
  }
  ApplyGuardOptionsOf(o.funnel, "", &c.scenario);
  if (o.iterations && (*o.iterations < 1 || *o.iterations > rl::DockingTrainingLimits::kMaxIterations)) {
    throw UsageError("--iterations " + std::to_string(*o.iterations) + " is out of range, expected 1 <= --iterations <= " +
                     std::to_string(rl::DockingTrainingLimits::kMaxIterations));
  }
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
              const std::string& label, const rl::ProcessGroup* group, rl::ExperimentRun* tables) {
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
  if (tables != nullptr) *tables = rl::ExperimentRunOf(run, out_dir);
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
                     int threads, const std::string& label, const rl::ProcessGroup* group,
                     rl::ExperimentRun* tables) {
  // Rank 0 of the group owns the folder (lock, cleanup); the others write nothing.
  if (group != nullptr && !group->is_root()) return TrainInto(config, out_dir, resume, threads, label, group, tables);
  return WithRunFolder(out_dir, label,
                       [&] { return TrainInto(config, out_dir, resume, threads, label, group, tables); });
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
  if (options.policy.empty()) throw UsageError("--policy CHECKPOINT is required");
  RequireRegularFile(options.policy, "--policy checkpoint");  // a FIFO would block the reading for ever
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
    throw UsageError("--steps " + std::to_string(steps) +
                     " is out of range, expected 4096 (one iteration) <= --steps <= " + std::to_string(kMaxSteps));
  }
  OutputFolder out = OutputFolder::Folder(out_folder);  // all results or none
  const std::string& out_dir = out.path();
  const int iterations = static_cast<int>((steps + 4095) / 4096);
  std::string csv = "iteration,steps,train_return,eval_return_mean,eval_return_std\n";
  const auto curve = rl::RunPendulumValidation(seed, steps, threads, [&](const rl::PendulumCurvePoint& p) {
    const std::string eval = p.evaluated ? FormatDouble(p.eval_mean) + "," + FormatDouble(p.eval_sd) : "nan,nan";
    if (p.iteration == 0) {
      csv += "0,0,nan," + eval + "\n";
      Print("Pendulum-v1 validation: " + std::to_string(iterations) + " iterations of 4096 steps; before training: " +
            Fixed(p.eval_mean, 1) + " +- " + Fixed(p.eval_sd, 1));
      return;
    }
    csv += std::to_string(p.iteration) + "," + std::to_string(p.steps) + "," + FormatDouble(p.train_return) + "," +
           eval + "\n";
    Print("iteration " + std::to_string(p.iteration) + "/" + std::to_string(iterations) + "  steps " +
          std::to_string(p.steps) + "  return " + Fixed(p.train_return, 1) +
          (p.evaluated ? "  greedy eval " + Fixed(p.eval_mean, 1) + " +- " + Fixed(p.eval_sd, 1) : std::string()) +
          "  KL " + Fixed(p.final_kl, 4) + "  " + Fixed(p.steps_per_second, 0) + " steps/s");
  });
  const double mean = curve.back().eval_mean, sd = curve.back().eval_sd;
  WriteFileAtomically(out_dir + "/pendulum_curve.csv", csv);
  rl::WritePendulumCurveFigure(out_dir);
  out.Commit();
  const bool within = std::abs(mean - (-172.0)) <= 104.0;
  const std::string result = "after " + std::to_string(curve.back().steps) + " steps: " + Fixed(mean, 1) +
                             " +- " + Fixed(sd, 1) + " over 100 greedy episodes; rl-baselines3-zoo: -172 +- 104";
  Print(result + (within ? " -> within the published spread" : ""));
  Print("results in " + out.final_path() + ": pendulum_curve.csv pendulum_curve.png");
  if (!within) return NegativeResult("Pendulum-v1 misses the published bound: " + result + " -> OUTSIDE the published spread");
  return kExitSuccess;
}

namespace {

// The options train and experiment share, bound to `o`.
void AddTrainOptions(CLI::App* cmd, TrainOptions& o) {
  const rl::DockingTrainingConfig defaults;
  ShowDefault(cmd->add_option("--config", o.config, "Training config YAML"), "the paper's settings");
  ShowDefault(cmd->add_option("--scenario", o.scenario,
                              "Scenario YAML replacing the config's (e.g. safedock plan's REF.scenario.yaml; a "
                              "planned scene adds collisions and distances to the experiment's report)"),
              "the config's");
  ShowDefault(cmd->add_option("--iterations", o.iterations, "PPO iterations per run (overrides the config)"),
              std::to_string(defaults.iterations) + ", or the config's");
  ShowDefault(cmd->add_option("--seed", o.seed, "Seed of networks, rollouts and evaluations (overrides the config)")
                  ->check(kSeed),
              std::to_string(defaults.ppo.seed) + ", or the config's");
  cmd->add_option("--out", o.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  AddThreadsOption(cmd, &o.threads, "Threads stepping the environments");
}

void AddTrainAndExperiment(CommandRegistry& registry) {
  auto train = std::make_shared<TrainOptions>();
  CLI::App* train_cmd = registry.app().add_subcommand("train", "Train a PPO policy on the docking task (one run)");
  AddTrainOptions(train_cmd, *train);
  ShowDefault(train_cmd->add_option("--funnel", train->funnel, "on or off (overrides the scenario)"), "the scenario's");
  train_cmd->add_option("--resume", train->resume, "Checkpoint to continue from (same config; --iterations may grow)");
  registry.Add(train_cmd, [train](const MpiSession& session) { return RunTrain(*train, session); }, true);

  auto experiment = std::make_shared<TrainOptions>();
  experiment->out_dir = "results/experiment";
  CLI::App* experiment_cmd = registry.app().add_subcommand(
      "experiment", "Train with and without the funnel from the same seed; write DIR/report.md with the paper's figures");
  AddTrainOptions(experiment_cmd, *experiment);
  experiment_cmd->add_option("--seeds", experiment->seeds,
                             "Training seeds per arm: seed, seed + 1, ... (figures show mean and min-max band)")
      ->capture_default_str();
  registry.Add(experiment_cmd, [experiment](const MpiSession& session) { return RunExperiment(*experiment, session); },
               true);
}

void AddEvaluateAndValidate(CommandRegistry& registry) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = registry.app().add_subcommand("evaluate", "Run a trained policy; write trajectories and summary.json");
  cmd->add_option("--policy", o->policy, "Checkpoint (a train run's checkpoints/*.ckpt)")->required();
  ShowDefault(cmd->add_option("--funnel", o->funnel, "on or off"), "as trained");
  ShowDefault(cmd->add_option("--filter", o->filter, FilterOptionHelp()), "as trained");
  ShowDefault(cmd->add_option("--config", o->config, "Scenario YAML"), "the training scenario");
  cmd->add_flag("--deterministic", o->deterministic, "Act with the policy's mean (default: sample, as training evaluates)");
  ShowDefault(cmd->add_option("--seed", o->seed, "Seed of the action noise")->check(kSeed),
              "the training's evaluation seed");
  cmd->add_option("--episodes", o->episodes, "Number of episodes")->capture_default_str();
  AddThreadsOption(cmd, &o->threads, "Episodes run in parallel");
  cmd->add_option("--out", o->out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  registry.Add(cmd, [o](const MpiSession&) { return RunEvaluate(*o); });

  CLI::App* validate = registry.app().add_subcommand("validate", "Validate the learning code against published results");
  validate->require_subcommand(1);
  struct PendulumOptions {
    std::string out = "results/validate-pendulum";
    std::uint64_t seed = 0;
    long steps = 102400;
    int threads = 1;
  };
  auto p = std::make_shared<PendulumOptions>();
  CLI::App* pendulum = validate->add_subcommand(
      "pendulum", "PPO on Gymnasium's Pendulum-v1 against rl-baselines3-zoo (-172 +- 104 after 100k steps)");
  pendulum->add_option("--out", p->out, "Folder for the results")->capture_default_str()->check(kOutPath);
  pendulum->add_option("--seed", p->seed, "Seed")->capture_default_str()->check(kSeed);
  pendulum->add_option("--steps", p->steps, "Environment steps (rounded up to 4096)")->capture_default_str();
  AddThreadsOption(pendulum, &p->threads, "Threads");
  registry.Add(pendulum, [p](const MpiSession&) { return RunValidatePendulum(p->out, p->seed, p->steps, p->threads); });
}

}  // namespace

void AddLearningCommands(CommandRegistry& registry) {
  AddTrainAndExperiment(registry);
  AddEvaluateAndValidate(registry);
}

}  // namespace safedock::apps
