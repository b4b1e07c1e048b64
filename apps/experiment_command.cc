// `safedock experiment`: the paper's protocol, PPO trained with and without the funnel
// controller from the same seeds, judged by rl::CheckSeedClaims on the whole series.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "exit_codes.h"
#include "learning_commands.h"
#include "mpi_session.h"
#include "test_failure.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/byte_codec.h"
#include "safedock/common/input_file.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/docking/experiment_aggregation.h"
#include "safedock/learning/docking/experiment_report.h"
#include "safedock/learning/docking/seed_claims.h"

namespace safedock::apps {
namespace {

namespace fs = std::filesystem;
using detail::Print;
using rl::DockingTrainingConfig;

// The experiment's settings as text: what must match for two runs to share a folder.
std::string SettingsText(const DockingTrainingConfig& on, const std::vector<std::uint64_t>& seeds) {
  DockingTrainingConfig c = on;
  c.ppo.seed = 0;
  std::string text = rl::DockingTrainingConfigToYaml(c) + "seeds:";
  for (std::uint64_t s : seeds) text += " " + std::to_string(s);
  return text + "\n";
}

// An experiment.yaml written by an earlier safedock (whose writer commented the
// settings differently), rewritten by today's: the same settings give the same text.
// Nothing if it does not read as a training config and a list of seeds.
std::optional<std::string> InTodaysFormat(const std::string& old, const std::string& file) {
  const std::size_t seeds = old.rfind("seeds:");
  if (seeds == std::string::npos) return std::nullopt;
  try {
    return rl::DockingTrainingConfigToYaml(rl::ParseDockingTrainingConfig(old.substr(0, seeds), file, ".")) +
           old.substr(seeds);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // other settings, or unreadable ones: refused below with the first differing line
  }
}

// Refuses to mix runs: DIR must be new, empty, or hold an experiment of exactly these settings.
void ClaimFolder(const std::string& dir, const std::string& settings) {
  const std::string file = dir + "/experiment.yaml";
  if (fs::exists(dir) && !fs::is_directory(dir)) throw std::invalid_argument("--out " + dir + " is not a folder");
  if (fs::exists(file)) {
    RequireRegularFile(file, "the experiment's settings");
    std::ifstream in(file);
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() != settings && InTodaysFormat(old.str(), file) != settings) {
      std::istringstream a(old.str()), b(settings);
      std::string la, lb;
      while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
      }
      throw std::invalid_argument(dir + " holds an experiment with other settings ('" + la + "' there, '" + lb +
                                  "' now); runs with different settings never share a folder: choose another --out");
    }
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw std::invalid_argument(dir + " exists and is not an experiment folder (no experiment.yaml): choose another --out");
  }
  fs::create_directories(dir);
  WriteFileAtomically(file, settings);
}

// One training run of the experiment: a seed and an arm.
struct TrainingJob {
  DockingTrainingConfig config;
  std::string out_dir, label;
};

// The 2K runs: every seed's funnel-on run, then every seed's funnel-off run. Dealt
// round robin (RankShare), so that when the ranks divide the seeds each rank gets as
// many of the costlier funnel-on runs (whole 60 s episodes) as of the others.
std::vector<TrainingJob> TrainingJobs(const DockingTrainingConfig& on, const std::vector<std::uint64_t>& seeds,
                                      const std::string& dir) {
  std::vector<TrainingJob> jobs;
  for (const bool funnel : {true, false}) {
    for (std::uint64_t seed : seeds) {
      const std::string base = seeds.size() == 1 ? dir : dir + "/seed_" + std::to_string(seed);
      const std::string tag = seeds.size() == 1 ? "" : " seed " + std::to_string(seed);
      DockingTrainingConfig c = on;
      c.ppo.seed = seed;
      c.scenario.safety_filter = FunnelSwitched(c.scenario.safety_filter, funnel);
      jobs.push_back({c, base + (funnel ? "/funnel_on" : "/funnel_off"),
                      std::string(funnel ? "[funnel on" : "[funnel off") + tag + "]" + (funnel ? "  " : " ")});
    }
  }
  return jobs;
}

// Every rank's trained runs as bytes: (job index, progress, evaluation, episodes) each.
std::string EncodeRuns(const std::vector<std::pair<int, rl::ExperimentRun>>& mine) {
  ByteWriter w;
  w.U64(mine.size());
  for (const auto& [job, run] : mine) {
    w.U64(static_cast<std::uint64_t>(job));
    for (const std::string* text : {&run.progress_text, &run.evaluation_text, &run.episodes_text}) w.Str(*text);
  }
  return w.Take();
}

// The runs of every job, in job order, from every rank's EncodeRuns (rank 0's work).
std::vector<rl::ExperimentRun> DecodeRuns(const std::vector<std::string>& gathered, const std::vector<TrainingJob>& jobs) {
  std::vector<rl::ExperimentRun> runs(jobs.size());
  std::vector<bool> seen(jobs.size(), false);
  for (const std::string& bytes : gathered) {
    ByteReader r(bytes, "the experiment's runs");
    for (std::size_t n = r.Count(jobs.size(), "runs"); n > 0; --n) {
      const auto job = static_cast<std::size_t>(r.Count(jobs.size() - 1, "a job index"));
      const std::string progress = r.Str(), evaluation = r.Str(), episodes = r.Str();
      runs[job] = rl::ParseExperimentRun(jobs[job].out_dir, progress, evaluation, episodes);
      seen[job] = true;
    }
    r.End();
  }
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!seen[j]) throw std::logic_error("no rank returned the experiment's run " + jobs[j].out_dir);
  }
  return runs;
}

// Trains every run (each rank its RankShare of them, into its own folder on the shared
// file system) and gathers the runs' tables, in memory, on rank 0 (empty elsewhere).
std::vector<rl::ExperimentSeedRuns> TrainAll(const DockingTrainingConfig& on, const std::vector<std::uint64_t>& seeds,
                              const std::string& dir, int threads, const MpiSession& session) {
  const std::vector<TrainingJob> jobs = TrainingJobs(on, seeds, dir);
  ThrowIfTestFailureRank(session, "experiment");
  const int num_jobs = static_cast<int>(jobs.size());
  std::vector<std::pair<int, rl::ExperimentRun>> mine;  // the runs this rank reports: job index, tables
  if (session.size() <= num_jobs) {
    const std::string rank = session.size() > 1 ? "rank " + std::to_string(session.rank()) + " " : "";
    for (const int j : RankShare(num_jobs, session.rank(), session.size())) {
      const TrainingJob& job = jobs[static_cast<std::size_t>(j)];
      mine.emplace_back(j, rl::ExperimentRun{});
      detail::TrainOne(job.config, job.out_dir, "", threads, rank + job.label, nullptr, &mine.back().second);
    }
  } else {
    // More ranks than runs: run j trains data-parallel on the ranks r with r mod 2K = j
    // (so the costlier funnel-on runs, first, get the extra ranks).
    const int j = session.rank() % num_jobs;
    const std::unique_ptr<rl::ProcessGroup> group = session.SplitGroup(j);
    const TrainingJob& job = jobs[static_cast<std::size_t>(j)];
    std::string ranks = j + num_jobs < session.size() ? "ranks " : "rank ";
    for (int r = j; r < session.size(); r += num_jobs) ranks += (r == j ? "" : ",") + std::to_string(r);
    rl::ExperimentRun tables;
    detail::TrainOne(job.config, job.out_dir, "", threads, ranks + " " + job.label, group.get(), &tables);
    if (session.rank() == j) mine.emplace_back(j, std::move(tables));  // the group's first rank reports it
  }
  // One process: the runs are here. Several: every rank's runs go to rank 0 (a collective,
  // so it also waits for every rank).
  std::vector<rl::ExperimentRun> all(jobs.size());
  if (session.size() == 1) {
    for (auto& [j, run] : mine) all[static_cast<std::size_t>(j)] = std::move(run);
  } else {
    const std::vector<std::string> gathered = session.AllGather(EncodeRuns(mine));
    if (!session.is_root()) return {};
    all = DecodeRuns(gathered, jobs);
  }
  std::vector<rl::ExperimentSeedRuns> runs;
  for (std::size_t k = 0; k < seeds.size(); ++k) runs.push_back({seeds[k], all[k], all[seeds.size() + k]});
  return runs;
}

// The training seeds: `count` consecutive ones from the config's seed.
std::vector<std::uint64_t> ExperimentSeeds(int count, const DockingTrainingConfig& on) {
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < count; ++k) seeds.push_back(on.ppo.seed + static_cast<std::uint64_t>(k));
  return seeds;
}

// The experiment: rank 0 claims `dir` (inside its lock, detail::WithRunFolder), every
// rank trains its share of the runs, rank 0 writes the report once all are done.
int ExperimentInto(const std::string& dir, const DockingTrainingConfig& on, const std::vector<std::uint64_t>& seeds,
                   int threads, const MpiSession& session) {
  if (session.is_root()) ClaimFolder(dir, SettingsText(on, seeds));
  session.Barrier();  // no rank writes into the folder before rank 0 has claimed it
  const auto start = std::chrono::steady_clock::now();
  const std::vector<rl::ExperimentSeedRuns> runs = TrainAll(on, seeds, dir, threads, session);
  if (!session.is_root()) return 0;
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;

  const std::vector<rl::ClaimVerdict> verdicts =
      rl::WriteExperimentReport(dir, {on, seeds, minutes, threads, session.size()}, runs);
  Print("report: " + dir + "/report.md");
  for (const auto& v : verdicts) Print("  " + v.claim + ": " + rl::VerdictName(v.verdict) + " (" + v.evidence + ")");
  return 0;
}

}  // namespace

int RunExperiment(const TrainOptions& options, const MpiSession& session) {
  detail::CheckThreads(options.threads);
  if (!options.resume.empty()) throw UsageError("experiment does not resume; use train --resume per run");
  if (options.seeds < 1 || options.seeds > 100) {
    throw UsageError("--seeds must be in [1, 100], got " + std::to_string(options.seeds));
  }
  const DockingTrainingConfig on = detail::ConfigFrom(options);
  const std::vector<std::uint64_t> seeds = ExperimentSeeds(options.seeds, on);
  const std::string dir = options.out_dir;
  // Rank 0 holds the experiment folder's lock; the others write only their run
  // folders (each under its own lock, detail::TrainOne).
  if (!session.is_root()) return ExperimentInto(dir, on, seeds, options.threads, session);
  return detail::WithRunFolder(dir, "", [&] { return ExperimentInto(dir, on, seeds, options.threads, session); });
}

}  // namespace safedock::apps
