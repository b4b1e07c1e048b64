#pragma once
/// @file
/// DockingTrainingRun: a PPO training run on the docking task, with evaluations, checkpoints and its output folder.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock {
class ConfigurationClearance;
}

namespace safedock::rl {

class PpoTrainer;
class ProcessGroup;
class ShardedRolloutCollector;
class VectorEnvironment;
class VectorRolloutCollector;
struct DockingTask;

/// One evaluation: `episodes` stochastic episodes of the current policy from fixed
/// seeds (the same at every evaluation of a run).
struct DockingEvaluation {
  int iteration = 0;            ///< iterations trained before it
  int episodes = 0;
  double mean_return = 0.0;
  int violations = 0;           ///< episodes that left the funnel
  double interventions = 0.0;   ///< funnel interventions (alpha onsets), summed over the episodes
  double peak_funnel_input = 0.0;  ///< max over episodes of max_t |alpha u_funnel|
  double max_e1 = 0.0;          ///< max over episodes of max_t phi |e|
  double mean_end_time = 0.0;   ///< mean episode length [s]: the survival time without the funnel
  double active_fraction = 0.0;  ///< mean over episodes of the fraction of time the filter acted (alpha > 0)
  /// Whether the run measures clearance (a scene; DockingTrainingRun's `clearance`).
  /// Without, collisions and min_target_distance are not measured (written as nan).
  bool has_clearance = false;
  int collisions = 0;           ///< episodes whose smallest clearance was <= 0
  double min_target_distance = 0.0;  ///< min over episodes of the smallest distance to the target [m]
  /// Without the funnel and with a scene: the same episodes run on to the horizon past
  /// their funnel exit (DockingTask::end_at_funnel_exit = false), measuring whether a
  /// violation becomes a collision. Not measured otherwise (nan in the tables).
  bool has_unstopped = false;
  int unstopped_collisions = 0;              ///< of those episodes, the ones that collide
  double unstopped_min_target_distance = 0.0;  ///< their smallest distance to the target [m]
  /// Per episode, as rows of EvaluationEpisodesHeader(): end time [s], violated (0/1),
  /// exit component (1-9, 0 for none or a continuous-test exit), active fraction,
  /// collided (0/1) and the smallest distance to the target [m] (nan without a scene).
  std::string episode_rows;
};

/// A training run writing into `out_dir`:
///   config.yaml        the effective configuration
///   scenario.yaml      the scenario it trains on
///   progress.csv       one row per iteration (training episodes' means, PPO statistics, timing)
///   evaluation.csv     one row per evaluation (before training, every evaluate_every, at the end)
///   evaluation_episodes.csv  one row per evaluation episode: end time, violated, exit component,
///                      active fraction, collided, smallest distance to the target
///   psi1_before.csv, psi1_after.csv   t, psi1_ref, funnel radius, psi1 of every evaluation episode
///                      (a second run of the same seeds with the 0.1 s log)
///   checkpoints/iteration_NNNNNN.ckpt every checkpoint_every iterations and at the end;
///   checkpoints/latest.ckpt           the newest
/// Every file is written atomically (complete or absent). Checkpoints hold the
/// learner (networks, optimisers, KL coefficient, normaliser, iteration), the
/// configuration and the CSV histories, so a resumed run continues bit for bit.
/// The seed of a run's evaluations (RunEpisodes' seed) for the run seed `run_seed`.
std::uint64_t DockingEvaluationSeed(std::uint64_t run_seed);

/// Data-parallel over several processes (`group`, e.g. the MPI ranks of `mpirun -np N
/// safedock train`): each process steps a contiguous share of the
/// config.num_environments environments and of the evaluation episodes, all exchange
/// their samples every iteration (ShardedRolloutCollector) and every process takes the
/// same PPO update, so the run equals one process's over the same environments bit for
/// bit, for any number of processes up to num_environments. After each iteration the
/// processes compare a checksum of their networks and normaliser and throw if one
/// differs (e.g. ranks on CPUs whose dense kernels round differently). Rank 0 alone
/// writes the files and calls `log`; a checkpoint resumes on any number of processes.
class DockingTrainingRun {
 public:
  /// A new run (nothing is written until Run). `threads` >= 1 steps the environments
  /// (per process). `group`: the processes training together (not owned, must outlive
  /// the run; null: this process alone). `clearance`: the scene's distance function
  /// (planning's LoadReferenceClearance for a planned reference; null: none), with
  /// which every episode also reports collisions and its distance to the target (the
  /// tables' collisions and min_target_distance columns; nan without). Throws
  /// std::invalid_argument if the group has more processes than the config has environments.
  DockingTrainingRun(DockingTrainingConfig config, std::string out_dir, int threads,
                     const ProcessGroup* group = nullptr,
                     std::shared_ptr<const ConfigurationClearance> clearance = nullptr);
  ~DockingTrainingRun();

  /// Continues from `checkpoint_path`: refuses (std::runtime_error with the reason) a
  /// corrupt file, another kind of checkpoint, one whose configuration differs
  /// from this run's in anything but `iterations`, or one whose tables have other
  /// columns (written by an older safedock).
  void Resume(const std::string& checkpoint_path);

  /// Trains up to config.iterations, calling `log` with one progress line per
  /// iteration (and a line per evaluation and checkpoint).
  void Run(const std::function<void(const std::string&)>& log);

  /// Evaluates the current policy (config.evaluation_episodes episodes, shared out
  /// over the group's processes; collective). The trajectories (psi1_csv) are made on
  /// rank 0 only.
  DockingEvaluation Evaluate(bool with_trajectories, std::string* psi1_csv = nullptr);

  const DockingTrainingConfig& config() const { return config_; }
  const std::vector<DockingEvaluation>& evaluations() const { return evaluations_; }
  PpoTrainer& trainer() { return *trainer_; }
  /// The tables as written to progress.csv, evaluation.csv and evaluation_episodes.csv
  /// (kept on every process of the group; rank 0 writes them).
  const std::string& progress_csv() const { return progress_csv_; }
  const std::string& evaluation_csv() const { return evaluation_csv_; }
  const std::string& evaluation_episodes_csv() const { return episodes_csv_; }
  /// The progress.csv header.
  static const char* ProgressHeader();
  /// The evaluation.csv header.
  static const char* EvaluationHeader();
  /// The evaluation_episodes.csv header.
  static const char* EvaluationEpisodesHeader();

 private:
  void WriteCheckpoint(const std::string& path) const;
  void WriteTables() const;
  std::vector<EpisodeRecord> RunEvaluationEpisodes(const std::shared_ptr<const DockingTask>& task,
                                                   int num_environments);
  std::string Psi1Csv(int num_environments, int episodes);
  void CheckProcessesAgree() const;
  void AddEvaluation(bool with_trajectories, const char* psi1_file, const std::function<void(const std::string&)>& log);
  bool has_clearance() const;  // the task records the clearance to a scene
  bool is_root() const;

  DockingTrainingConfig config_;
  std::string out_dir_;
  int threads_;
  std::shared_ptr<const DockingTask> task_;
  std::shared_ptr<const DockingTask> logging_task_;
  std::shared_ptr<const DockingTask> unstopped_task_;  // funnel off with a scene: episodes past the exit
  std::unique_ptr<VectorEnvironment> envs_;
  const ProcessGroup* group_ = nullptr;
  std::unique_ptr<VectorRolloutCollector> collector_;          // this process's environments
  std::unique_ptr<ShardedRolloutCollector> sharded_collector_;  // over the group (null: alone)
  std::unique_ptr<PpoTrainer> trainer_;
  std::string progress_csv_;
  std::string evaluation_csv_;
  std::string episodes_csv_;
  std::vector<DockingEvaluation> evaluations_;
};

}  // namespace safedock::rl
