#include "safedock/learning/docking/docking_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/crc32.h"
#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/derive_seed.h"
#include "safedock/learning/rl/ppo_trainer.h"
#include "safedock/learning/rl/process_group.h"
#include "safedock/learning/rl/rollout_bytes.h"
#include "safedock/learning/rl/sharded_rollout_collector.h"
#include "safedock/systems/control/funnel_function.h"

namespace safedock::rl {

namespace {

constexpr const char* kCheckpointKind = "safedock-docking-training";
constexpr std::uint64_t kEvaluationStream = 0xE7A1ULL;

double MetricOf(const EpisodeMetrics& m, const char* name) {
  for (const auto& [n, v] : m) {
    if (n == name) return v;
  }
  return 0.0;
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600) o << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else if (s >= 60) o << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  else o << s << "s";
  return o.str();
}

std::unique_ptr<VectorEnvironment> MakeEnvironments(const std::shared_ptr<const DockingTask>& task, int n,
                                                    int threads) {
  return std::make_unique<VectorEnvironment>(
      [task](int) { return std::make_unique<DockingEnvironment>(task); }, n, threads);
}

// Throws unless the checkpoint's table `section` has this version's columns.
void RequireHeader(const Checkpoint& checkpoint, const std::string& path, const char* section, const char* header) {
  const std::string& table = checkpoint.Get(section);
  const std::string first = table.substr(0, table.find('\n'));
  if (first != header) {
    throw std::runtime_error(path + ": its '" + section + "' table has the columns '" + first + "', this version writes '" +
                             header + "' (a checkpoint of an older safedock): train anew, or resume with the version "
                             "that wrote it");
  }
}

// The config as YAML, with `iterations` left out (a resumed run may train longer).
std::string Fingerprint(DockingTrainingConfig c) {
  c.iterations = 1;
  return DockingTrainingConfigToYaml(c);
}

}  // namespace

const char* DockingTrainingRun::ProgressHeader() {
  return "iteration,samples,total_samples,episodes,mean_return,mean_length,violations,interventions,"
         "peak_funnel_input,max_e1,kl,kl_coeff,entropy,value_loss,surrogate,active_fraction,collisions,"
         "min_target_distance,collect_s,update_s";
}

const char* DockingTrainingRun::EvaluationHeader() {
  return "iteration,episodes,mean_return,violations,interventions,interventions_per_episode,peak_funnel_input,max_e1,"
         "mean_end_time,active_fraction,collisions,min_target_distance,unstopped_collisions,"
         "unstopped_min_target_distance";
}

const char* DockingTrainingRun::EvaluationEpisodesHeader() {
  return "iteration,episode,end_time,violated,exit_component,active_fraction,collided,min_target_distance";
}

DockingTrainingRun::DockingTrainingRun(DockingTrainingConfig config, std::string out_dir, int threads,
                                       const ProcessGroup* group,
                                       std::shared_ptr<const ConfigurationClearance> clearance)
    : config_(std::move(config)),
      out_dir_(std::move(out_dir)),
      threads_(threads),
      group_(group) {
  ValidateDockingTrainingConfig(config_);
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(threads));
  const int processes = group_ != nullptr ? group_->size() : 1;
  if (processes > config_.num_environments) {
    throw std::invalid_argument("data-parallel training on " + std::to_string(processes) + " processes needs at least " +
                                "one environment each, but num_environments = " +
                                std::to_string(config_.num_environments) +
                                ": run on at most that many processes, or raise num_environments");
  }
  DockingScenario scenario = config_.scenario;
  scenario.log_period = 0.0;
  task_ = DockingTask::Make(scenario, config_.observation, config_.exit_test, clearance);
  scenario.log_period = config_.scenario.log_period > 0.0 ? config_.scenario.log_period : 0.1;
  logging_task_ = DockingTask::Make(scenario, config_.observation, config_.exit_test);
  if (clearance && !config_.scenario.safety_filter.guarded()) {
    scenario.log_period = 0.0;
    unstopped_task_ = DockingTask::Make(scenario, config_.observation, FunnelExitTest::kSampledComponents, clearance,
                                        /*end_at_funnel_exit=*/false);
  }
  const IndexRange share = ContiguousShare(config_.num_environments, group_ != nullptr ? group_->rank() : 0, processes);
  envs_ = MakeEnvironments(task_, share.size(), threads);
  collector_ = std::make_unique<VectorRolloutCollector>(*envs_, config_.steps_per_environment,
                                                        DeriveSeed({config_.ppo.seed, 0xC011EC7ULL}), true, share.begin);
  if (processes > 1) sharded_collector_ = std::make_unique<ShardedRolloutCollector>(*collector_, *group_);
  trainer_ = std::make_unique<PpoTrainer>(config_.ppo, envs_->observation_size(), envs_->action_size());
  trainer_->updater().set_num_threads(threads);
  progress_csv_ = std::string(ProgressHeader()) + "\n";
  evaluation_csv_ = std::string(EvaluationHeader()) + "\n";
  episodes_csv_ = std::string(EvaluationEpisodesHeader()) + "\n";
}

DockingTrainingRun::~DockingTrainingRun() = default;

namespace {

// The checkpoint's scenario as this version writes it: compared by value, not by the
// text an earlier version wrote (its comments and key order may differ).
std::string SavedScenarioYaml(const Checkpoint& checkpoint, const std::string& path) {
  try {
    return DockingScenarioToYaml(ParseDockingScenario(checkpoint.Get("scenario"), path + " [scenario]"));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("checkpoint's scenario is unreadable: ") + e.what());
  }
}

}  // namespace

void DockingTrainingRun::Resume(const std::string& checkpoint_path) {
  const Checkpoint checkpoint = Checkpoint::Load(checkpoint_path);
  checkpoint.RequireKind(kCheckpointKind);
  DockingTrainingConfig saved;
  try {
    saved = ParseDockingTrainingConfig(checkpoint.Get("config"), checkpoint_path + " [config]", "");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("checkpoint's configuration is unreadable: ") + e.what());
  }
  // The scenario is compared by value (its file may have moved).
  saved.scenario = config_.scenario;
  saved.scenario_file = config_.scenario_file;
  const std::string mine = Fingerprint(config_), theirs = Fingerprint(saved);
  if (mine != theirs || DockingScenarioToYaml(config_.scenario) != SavedScenarioYaml(checkpoint, checkpoint_path)) {
    std::istringstream a(mine), b(theirs);
    std::string la, lb;
    while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
    }
    const std::string what = mine != theirs ? "'" + lb + "' in the checkpoint, '" + la + "' now"
                                            : "the scenario differs";
    throw std::runtime_error(checkpoint_path + ": trained with another configuration (" + what +
                             "); resume with the same config (only iterations may change)");
  }
  for (const char* section : {"progress", "evaluation"}) {
    if (checkpoint.Get(section).empty()) {
      throw std::runtime_error("checkpoint '" + checkpoint_path + "' section '" + section +
                               "' is empty, expected its CSV header and rows");
    }
  }
  RequireHeader(checkpoint, checkpoint_path, "progress", ProgressHeader());
  RequireHeader(checkpoint, checkpoint_path, "evaluation", EvaluationHeader());
  if (checkpoint.Has("evaluation_episodes")) {
    RequireHeader(checkpoint, checkpoint_path, "evaluation_episodes", EvaluationEpisodesHeader());
  }
  trainer_->RestoreFromCheckpoint(checkpoint);
  progress_csv_ = checkpoint.Get("progress");
  evaluation_csv_ = checkpoint.Get("evaluation");
  episodes_csv_ = checkpoint.Has("evaluation_episodes") ? checkpoint.Get("evaluation_episodes")
                                                        : std::string(EvaluationEpisodesHeader()) + "\n";
  evaluations_.clear();
  std::istringstream rows(evaluation_csv_);
  std::string line;
  std::getline(rows, line);
  while (std::getline(rows, line)) {
    DockingEvaluation e;
    char comma;
    std::istringstream r(line);
    r >> e.iteration >> comma >> e.episodes >> comma >> e.mean_return >> comma >> e.violations >> comma >>
        e.interventions;
    evaluations_.push_back(e);
  }
}

bool DockingTrainingRun::is_root() const { return group_ == nullptr || group_->is_root(); }

// The evaluation's statistics pass: episode e on rank e mod N (RankShare order), all
// records gathered on every rank in episode order.
std::vector<EpisodeRecord> DockingTrainingRun::RunEvaluationEpisodes(const std::shared_ptr<const DockingTask>& task,
                                                                      int num_environments) {
  const std::uint64_t seed = DockingEvaluationSeed(config_.ppo.seed);
  const int processes = group_ != nullptr ? group_->size() : 1;
  if (processes == 1) {
    auto envs = MakeEnvironments(task, num_environments, threads_);
    return RunEpisodes(trainer_->model(), *envs, config_.evaluation_episodes, seed, true);
  }
  std::vector<int> mine;
  for (int e = group_->rank(); e < config_.evaluation_episodes; e += processes) mine.push_back(e);
  std::vector<EpisodeRecord> local;
  if (!mine.empty()) {
    auto envs = MakeEnvironments(task, std::min(num_environments, static_cast<int>(mine.size())), threads_);
    local = RunEpisodes(trainer_->model(), *envs, mine, seed, true);
  }
  const std::vector<std::string> bytes = group_->AllGather(EncodeEpisodeRecords(local));
  std::vector<EpisodeRecord> records(static_cast<std::size_t>(config_.evaluation_episodes));
  for (int r = 0; r < processes; ++r) {
    const std::vector<EpisodeRecord> part = DecodeEpisodeRecords(bytes[static_cast<std::size_t>(r)]);
    for (std::size_t k = 0; k < part.size(); ++k) {
      records[static_cast<std::size_t>(r) + k * static_cast<std::size_t>(processes)] = part[k];
    }
  }
  return records;
}

// The evaluation's trajectory pass (the same seeds with the log): t, psi1_ref, the
// funnel radius and every episode's psi1.
std::string DockingTrainingRun::Psi1Csv(int num_environments, int episodes) {
  std::vector<std::vector<double>> psi1(static_cast<std::size_t>(episodes));
  std::vector<double> times, psi1_ref;
  const auto& columns = DockingDiagram::LogColumns();
  const int psi1_col = static_cast<int>(std::find(columns.begin(), columns.end(), "psi1") - columns.begin());
  const int ref_col = static_cast<int>(std::find(columns.begin(), columns.end(), "psi1_ref") - columns.begin());
  auto on_end = [&](int e, const Environment& env) {
    const VectorLog log = static_cast<const DockingEnvironment&>(env).GetLog();
    auto& column = psi1[static_cast<std::size_t>(e)];
    for (int i = 0; i < log.num_samples(); ++i) {
      column.push_back(log.value(i)[psi1_col]);
      if (i >= static_cast<int>(times.size())) {
        times.push_back(log.time(i));
        psi1_ref.push_back(log.value(i)[ref_col]);
      }
    }
  };
  auto logging = MakeEnvironments(logging_task_, num_environments, threads_);
  RunEpisodes(trainer_->model(), *logging, episodes, DockingEvaluationSeed(config_.ppo.seed), true, on_end);
  const FunnelFunction phi = MakeScenarioFunnel(config_.scenario);
  std::string out = "t,psi1_ref,funnel_radius";
  for (int e = 0; e < episodes; ++e) out += ",psi1_" + std::to_string(e);
  out += "\n";
  for (std::size_t i = 0; i < times.size(); ++i) {
    out += FormatDouble(times[i]) + "," + FormatDouble(psi1_ref[i]) + "," + FormatDouble(phi.radius(times[i]));
    for (const auto& column : psi1) out += "," + (i < column.size() ? FormatDouble(column[i]) : std::string("nan"));
    out += "\n";
  }
  return out;
}

DockingEvaluation DockingTrainingRun::Evaluate(bool with_trajectories, std::string* psi1_csv) {
  // The statistics always come from the task without the log: the log's samples stop
  // the integrator, which changes the numbers in the last digits, and an evaluation
  // must not depend on whether trajectories were asked for. The trajectories are a
  // second pass over the same seeds.
  const int n = std::min(config_.evaluation_episodes, std::max(10, 2 * threads_));
  const std::vector<EpisodeRecord> records = RunEvaluationEpisodes(task_, n);
  DockingEvaluation ev;
  ev.iteration = trainer_->iteration();
  ev.episodes = static_cast<int>(records.size());
  ev.has_clearance = has_clearance();
  ev.min_target_distance = has_clearance() ? std::numeric_limits<double>::infinity() : NAN;
  const double n_records = static_cast<double>(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    const EpisodeMetrics& m = records[k].metrics;
    const bool violated = MetricOf(m, "violated") > 0.5, collided = MetricOf(m, "collided") > 0.5;
    ev.mean_return += records[k].episode_return / n_records;
    ev.mean_end_time += MetricOf(m, "end_time") / n_records;
    ev.active_fraction += MetricOf(m, "active_fraction") / n_records;
    ev.episode_rows += std::to_string(ev.iteration) + "," + std::to_string(k) + "," +
                       FormatDouble(MetricOf(m, "end_time")) + "," + (violated ? "1" : "0") + "," +
                       FormatDouble(MetricOf(m, "exit_component")) + "," +
                       FormatDouble(MetricOf(m, "active_fraction")) + "," +
                       (has_clearance() ? (collided ? "1," : "0,") + FormatDouble(MetricOf(m, "min_target_distance"))
                                       : std::string("nan,nan")) +
                       "\n";
    ev.violations += violated ? 1 : 0;
    ev.collisions += collided ? 1 : 0;
    ev.interventions += MetricOf(m, "interventions");
    ev.peak_funnel_input = std::max(ev.peak_funnel_input, MetricOf(m, "peak_funnel_input"));
    ev.max_e1 = std::max(ev.max_e1, MetricOf(m, "max_e1"));
    if (has_clearance()) ev.min_target_distance = std::min(ev.min_target_distance, MetricOf(m, "min_target_distance"));
  }
  ev.unstopped_min_target_distance = NAN;
  if (unstopped_task_) {
    ev.has_unstopped = true;
    ev.unstopped_min_target_distance = std::numeric_limits<double>::infinity();
    for (const EpisodeRecord& r : RunEvaluationEpisodes(unstopped_task_, n)) {
      ev.unstopped_collisions += MetricOf(r.metrics, "collided") > 0.5 ? 1 : 0;
      ev.unstopped_min_target_distance =
          std::min(ev.unstopped_min_target_distance, MetricOf(r.metrics, "min_target_distance"));
    }
  }
  if (with_trajectories && psi1_csv != nullptr && is_root()) *psi1_csv = Psi1Csv(n, ev.episodes);
  return ev;
}

// Throws unless every process of the group holds the same networks and normaliser
// (a CRC-32 of their bits): the processes' updates must have been identical.
void DockingTrainingRun::CheckProcessesAgree() const {
  if (group_ == nullptr || group_->size() == 1) return;
  const ActorCritic& model = trainer_->model();
  PpoUpdater::Network::Vector params;
  std::uint32_t crc = 0;
  for (const auto* net : {&model.policy(), &model.value()}) {
    net->GetParameters(&params);
    crc = Crc32Update(crc, std::string_view(reinterpret_cast<const char*>(params.data()),
                                            sizeof(float) * static_cast<std::size_t>(params.size())));
  }
  for (const Eigen::VectorXd* v : {&model.normalizer().mean(), &model.normalizer().variance()}) {
    crc = Crc32Update(crc, std::string_view(reinterpret_cast<const char*>(v->data()),
                                            sizeof(double) * static_cast<std::size_t>(v->size())));
  }
  const std::string mine = std::to_string(crc);
  const std::vector<std::string> all = group_->AllGather(mine);
  for (std::size_t r = 1; r < all.size(); ++r) {
    if (all[r] != all[0]) {
      throw std::runtime_error("after iteration " + std::to_string(trainer_->iteration()) + " the learner of rank " +
                               std::to_string(r) + " differs from rank 0's (checksum " + all[r] + " vs " + all[0] +
                               "): the processes' PPO updates were not identical (CPUs whose dense kernels round "
                               "differently?): set SAFEDOCK_SIMD to a kernel set every node has, "
                               "e.g. SAFEDOCK_SIMD=generic");
    }
  }
}

void DockingTrainingRun::WriteCheckpoint(const std::string& path) const {
  Checkpoint checkpoint(kCheckpointKind);
  trainer_->AddToCheckpoint(&checkpoint);
  checkpoint.Add("config", DockingTrainingConfigToYaml(config_));
  checkpoint.Add("scenario", DockingScenarioToYaml(config_.scenario));
  checkpoint.Add("progress", progress_csv_);
  checkpoint.Add("evaluation", evaluation_csv_);
  checkpoint.Add("evaluation_episodes", episodes_csv_);
  checkpoint.Save(path);
}

void DockingTrainingRun::WriteTables() const {
  WriteFileAtomically(out_dir_ + "/progress.csv", progress_csv_);
  WriteFileAtomically(out_dir_ + "/evaluation.csv", evaluation_csv_);
  WriteFileAtomically(out_dir_ + "/evaluation_episodes.csv", episodes_csv_);
}

namespace {

// evaluation.csv's row for `ev`.
std::string EvaluationRow(const DockingEvaluation& ev) {
  std::ostringstream row;
  row << ev.iteration << "," << ev.episodes << "," << FormatDouble(ev.mean_return) << "," << ev.violations << ","
      << FormatDouble(ev.interventions) << "," << FormatDouble(ev.interventions / ev.episodes) << ","
      << FormatDouble(ev.peak_funnel_input) << "," << FormatDouble(ev.max_e1) << ","
      << FormatDouble(ev.mean_end_time) << "," << FormatDouble(ev.active_fraction) << ","
      << (ev.has_clearance ? std::to_string(ev.collisions) : std::string("nan")) << ","
      << FormatDouble(ev.min_target_distance) << ","
      << (ev.has_unstopped ? std::to_string(ev.unstopped_collisions) : std::string("nan")) << ","
      << FormatDouble(ev.unstopped_min_target_distance) << "\n";
  return row.str();
}

// The progress line for `ev`.
std::string EvaluationLine(const DockingEvaluation& ev) {
  std::ostringstream line;
  line << "evaluation after " << ev.iteration << " iterations: " << ev.episodes << " episodes, mean return "
       << FormatFixed(ev.mean_return, 3) << ", " << ev.violations << " violations, " << FormatFixed(ev.interventions, 0)
       << " interventions, peak funnel input " << FormatFixed(ev.peak_funnel_input, 3) << ", active "
       << FormatFixed(100.0 * ev.active_fraction, 1) << " %";
  if (ev.has_clearance) {
    line << ", " << ev.collisions << " collisions, closest to the target " << FormatFixed(ev.min_target_distance, 3)
         << " m";
  }
  if (ev.has_unstopped) {
    line << "; run on past the exit: " << ev.unstopped_collisions << " collisions, closest "
         << FormatFixed(ev.unstopped_min_target_distance, 3) << " m";
  }
  return line.str();
}

// What an iteration's finished training episodes add up to.
struct EpisodeTally {
  int violations = 0, collisions = 0;
  double peak = 0.0, max_e1 = 0.0;
  double closest = NAN;  // the smallest distance to the target (NaN: not measured, or no episode)
};

EpisodeTally Tally(const IterationStats& s, bool clearance) {
  EpisodeTally t;
  if (clearance && s.episodes > 0) t.closest = std::numeric_limits<double>::infinity();
  for (const auto& e : s.episode_records) {
    t.violations += MetricOf(e.metrics, "violated") > 0.5 ? 1 : 0;
    t.collisions += MetricOf(e.metrics, "collided") > 0.5 ? 1 : 0;
    t.peak = std::max(t.peak, MetricOf(e.metrics, "peak_funnel_input"));
    t.max_e1 = std::max(t.max_e1, MetricOf(e.metrics, "max_e1"));
    if (clearance) t.closest = std::min(t.closest, MetricOf(e.metrics, "min_target_distance"));
  }
  return t;
}

// progress.csv's row for iteration `s`.
std::string ProgressRow(const IterationStats& s, const EpisodeTally& t, bool clearance) {
  std::ostringstream row;
  row << s.iteration << "," << s.samples << "," << s.total_samples << "," << s.episodes << ","
      << FormatDouble(s.mean_return) << "," << FormatDouble(s.mean_length) << "," << t.violations << ","
      << FormatDouble(s.Metric("interventions")) << "," << FormatDouble(t.peak) << "," << FormatDouble(t.max_e1) << ","
      << FormatDouble(s.update.final_kl) << "," << FormatDouble(s.update.kl_coeff_after) << ","
      << FormatDouble(s.update.mean_entropy) << "," << FormatDouble(s.update.mean_value_loss) << ","
      << FormatDouble(s.update.mean_surrogate) << "," << FormatDouble(s.Metric("active_fraction")) << ","
      << (clearance ? std::to_string(t.collisions) : std::string("nan")) << "," << FormatDouble(t.closest) << ","
      << FormatDouble(s.collect_seconds) << "," << FormatDouble(s.update_seconds) << "\n";
  return row.str();
}

// The progress line for iteration `s` of `iterations` (`eta` in seconds).
std::string ProgressLine(const IterationStats& s, const EpisodeTally& t, int iterations, bool funnel, bool clearance,
                         double eta) {
  const double interventions = s.Metric("interventions");
  std::ostringstream line;
  line << "iteration " << s.iteration << "/" << iterations << "  return " << FormatFixed(s.mean_return, 3)
       << "  episodes " << s.episodes << "  "
       << (funnel ? "interventions/episode " + FormatFixed(interventions, 2)
                  : "violations " + FormatFixed(static_cast<double>(t.violations), 0));
  if (funnel) line << "  violations " << t.violations;
  if (clearance) line << "  collisions " << t.collisions;
  line << "  KL " << FormatFixed(s.update.final_kl, 4) << "  entropy " << FormatFixed(s.update.mean_entropy, 2) << "  "
       << FormatFixed(s.samples / std::max(1e-9, s.collect_seconds + s.update_seconds), 0) << " steps/s  ETA "
       << Duration(eta);
  return line.str();
}

}  // namespace

bool DockingTrainingRun::has_clearance() const { return task_->docking.clearance_monitor != nullptr; }

void DockingTrainingRun::AddEvaluation(bool with_trajectories, const char* psi1_file,
                                       const std::function<void(const std::string&)>& log) {
  std::string psi1;
  const DockingEvaluation ev = Evaluate(with_trajectories, &psi1);
  evaluations_.push_back(ev);
  evaluation_csv_ += EvaluationRow(ev);
  episodes_csv_ += ev.episode_rows;
  if (with_trajectories && is_root()) WriteFileAtomically(out_dir_ + "/" + psi1_file, psi1);
  log(EvaluationLine(ev));
}

void DockingTrainingRun::Run(const std::function<void(const std::string&)>& print) {
  const bool root = is_root();
  auto log = [&](const std::string& line) {
    if (root) print(line);
  };
  if (root) {
    std::filesystem::create_directories(out_dir_ + "/checkpoints");
    WriteFileAtomically(out_dir_ + "/config.yaml", DockingTrainingConfigToYaml(config_));
    WriteFileAtomically(out_dir_ + "/scenario.yaml", DockingScenarioToYaml(config_.scenario));
  }
  if (trainer_->iteration() == 0) {
    AddEvaluation(true, "psi1_before.csv", log);
    if (root) WriteTables();
  }
  const auto start = std::chrono::steady_clock::now();
  const int first = trainer_->iteration();
  while (trainer_->iteration() < config_.iterations) {
    const IterationStats s = sharded_collector_ ? trainer_->RunIteration(*sharded_collector_)
                                                : trainer_->RunIteration(*collector_);
    CheckProcessesAgree();
    const EpisodeTally tally = Tally(s, has_clearance());
    progress_csv_ += ProgressRow(s, tally, has_clearance());
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / (s.iteration - first) * (config_.iterations - s.iteration);
    log(ProgressLine(s, tally, config_.iterations, config_.scenario.safety_filter.guarded(), has_clearance(), eta));
    const bool last = s.iteration == config_.iterations;
    if (last) {
      AddEvaluation(true, "psi1_after.csv", log);
    } else if (config_.evaluate_every > 0 && s.iteration % config_.evaluate_every == 0) {
      AddEvaluation(false, nullptr, log);
    }
    if (!root) continue;
    WriteTables();
    if (last || s.iteration % config_.checkpoint_every == 0) {
      std::ostringstream name;
      name << out_dir_ << "/checkpoints/iteration_" << std::setw(6) << std::setfill('0') << s.iteration << ".ckpt";
      WriteCheckpoint(name.str());
      WriteCheckpoint(out_dir_ + "/checkpoints/latest.ckpt");
      log("checkpoint " + name.str());
    }
  }
}

std::uint64_t DockingEvaluationSeed(std::uint64_t run_seed) { return DeriveSeed({run_seed, kEvaluationStream}); }

}  // namespace safedock::rl
