#pragma once
/// @file
/// `safedock train`, `evaluate`, `experiment` and `validate pendulum`: the learning commands.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "mpi_session.h"
#include "safedock/learning/docking/docking_training_config.h"

namespace safedock::rl {
struct ExperimentRun;
}  // namespace safedock::rl

namespace safedock::apps {

class CommandRegistry;

/// Options shared by train and experiment.
struct TrainOptions {
  std::string config;                  ///< training config YAML; empty: the paper's settings
  std::string scenario;                ///< scenario YAML replacing the config's; empty: the config's
  std::string funnel;                  ///< on | off | "" (the scenario's)
  std::optional<int> iterations;       ///< overrides the config
  std::optional<std::uint64_t> seed;   ///< overrides the config
  std::string out_dir = "results/train";
  std::string resume;                  ///< checkpoint to continue from
  int threads = 1;                     ///< the command line's default: the cores available
  int seeds = 1;                       ///< experiment: training seeds per arm (seed, seed + 1, ...)
};

/// Options of `safedock evaluate`.
struct EvaluateOptions {
  std::string policy;                  ///< checkpoint file
  std::string funnel;                  ///< on | off | "" (as trained)
  std::string filter;                  ///< a SafetyLayerRegistry name, or "" (as trained)
  std::string config;                  ///< scenario YAML; "" = the training scenario
  bool deterministic = false;          ///< act with the mean (default: sample, as training's evaluations)
  std::optional<std::uint64_t> seed;   ///< default: the training's evaluation seed
  int episodes = 100;
  int threads = 1;                     ///< the command line's default: the cores available
  std::string out_dir = "results/evaluate";
};

/// Trains (or resumes) one run; writes the run folder (see DockingTrainingRun). Over
/// several ranks of `session` the run is data-parallel (each rank a share of the
/// environments, the same result as one process); rank 0 writes the folder.
int RunTrain(const TrainOptions& options, const MpiSession& session);
/// Runs the checkpoint's policy in the docking diagram (as `safedock simulate --policy
/// CKPT`, without figures) for `episodes` episodes; writes episode CSVs and summary.json.
int RunEvaluate(const EvaluateOptions& options);
/// Trains with and without the funnel from the same seeds and writes DIR/report.md with figures
/// (apps/experiment_command.cc). Over several ranks of `session` the 2 x seeds runs are
/// spread over them (RankShare; ranks beyond the number of runs idle), each run writing
/// its own folder on the shared file system; rank 0 claims the folder and, once every
/// rank is done and has sent it its runs' tables (in memory, no file read back), writes
/// the report, equal to one process's but for the wall time.
int RunExperiment(const TrainOptions& options, const MpiSession& session);

/// Shared by the learning commands.
namespace detail {
/// Prints one line and flushes.
void Print(const std::string& line);
/// `v` with `digits` decimals.
std::string Fixed(double v, int digits);
/// Throws std::invalid_argument for threads < 1.
void CheckThreads(int threads);
/// The training config of `options` (file, --funnel, --iterations, --seed), validated.
rl::DockingTrainingConfig ConfigFrom(const TrainOptions& options);
/// Runs `body` on a run folder that later runs reuse on purpose (train's --resume,
/// experiment): holds the folder's OutputLock (a second run on it is refused, naming
/// the pid), first removes the stale temporaries of killed runs (RemoveStaleTemporaryFiles,
/// printed with `label`), and if `body` throws while the folder, which did not exist
/// before, holds no checkpoint (*.ckpt) yet, removes it: a run that fails before its
/// first checkpoint leaves nothing new behind. Returns what `body` returns.
int WithRunFolder(const std::string& dir, const std::string& label, const std::function<int()>& body);
/// Trains (or resumes) one run into `out_dir` (in WithRunFolder), progress lines prefixed by `label`;
/// data-parallel over `group` if it is not null (its rank 0 holds the folder and prints).
/// If `tables` is not null, it receives the run's tables from memory (rl::ExperimentRunOf).
int TrainOne(const rl::DockingTrainingConfig& config, const std::string& out_dir, const std::string& resume,
             int threads, const std::string& label, const rl::ProcessGroup* group = nullptr,
             rl::ExperimentRun* tables = nullptr);
}  // namespace detail
/// Trains PPO on Pendulum-v1 for `steps` steps and compares with rl-baselines3-zoo's
/// published result: 0 within its spread, 3 (a negative result, said on stderr) outside.
int RunValidatePendulum(const std::string& out_dir, std::uint64_t seed, long steps, int threads);

/// Adds `safedock train`, `experiment`, `evaluate` and `validate pendulum` to `registry`.
void AddLearningCommands(CommandRegistry& registry);

}  // namespace safedock::apps
