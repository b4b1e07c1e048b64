#pragma once
/// @file
/// The numbers of `safedock experiment`'s report from its runs' tables: the series the
/// paper's claims are judged on (means over the seeds), pooled sums and minima, the
/// funnel-off run's exit diagnostics and the tube's series.

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "safedock/common/csv.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/docking/seed_claims.h"
#include "safedock/learning/docking/tube_claims.h"

namespace safedock::rl {

/// One training run's tables (DockingTrainingRun's progress.csv, evaluation.csv and
/// evaluation_episodes.csv), in memory.
struct ExperimentRun {
  std::string dir;  ///< the run's folder, for messages
  NumericCsv progress, evaluation, episodes;
  /// The CSV texts they were parsed from (ParseExperimentRun), e.g. to send them to another process.
  std::string progress_text, evaluation_text, episodes_text;

  /// Column `name` of `table` (one of the three); throws std::runtime_error naming the
  /// run's table and the column if there is none.
  std::vector<double> Column(const NumericCsv& table, const std::string& name) const;
};

/// One training seed's two runs.
struct ExperimentSeedRuns {
  std::uint64_t seed = 0;
  ExperimentRun on, off;
};

/// The three tables of a run, from their CSV texts (as DockingTrainingRun keeps them:
/// progress_csv(), evaluation_csv(), evaluation_episodes_csv()); `dir` names the run in
/// messages. NaN where a value was not measured.
ExperimentRun ParseExperimentRun(const std::string& dir, const std::string& progress_csv,
                                 const std::string& evaluation_csv, const std::string& episodes_csv);
/// The tables of `run`, in memory (ParseExperimentRun of its CSV texts).
ExperimentRun ExperimentRunOf(const DockingTrainingRun& run, const std::string& dir);

/// The run's series as CheckSeedClaims judges them.
ArmSeries ArmSeriesOf(const ExperimentRun& run);
/// Each seed's two runs as ExperimentSeries.
std::vector<ExperimentSeries> PerSeedSeries(const std::vector<ExperimentSeedRuns>& runs, int evaluation_episodes);
/// Element-wise mean of series (the shortest length wins); `xs` not empty.
std::vector<double> MeanOf(const std::vector<std::vector<double>>& xs);
/// The mean over the seeds of each arm's series (one seed: that seed's series).
ExperimentSeries MeanSeries(const std::vector<ExperimentSeries>& per_seed);

/// Sum and minimum of the finite values of a column over every seed's run of one arm.
struct PooledColumn {
  double sum = 0.0;
  double min = std::numeric_limits<double>::infinity();
};
/// The column `name` of evaluation.csv (`evaluation`) or progress.csv of the funnel-on
/// (`on`) or funnel-off runs, pooled over the seeds.
PooledColumn Pool(const std::vector<ExperimentSeedRuns>& runs, bool on, bool evaluation, const std::string& name);
/// Whether the runs measured their clearance to a planned scene (numbers, not NaN, in
/// evaluation.csv's collisions column).
bool MeasuresClearance(const std::vector<ExperimentSeedRuns>& runs);

/// When and how the funnel-off runs' evaluation episodes ended (all seeds pooled).
struct FunnelOffExits {
  std::map<int, int> first_component;  ///< exit component (1-9) -> episodes that left through it first
  std::vector<int> end_first, end_last;  ///< episodes per whole second of their end, first and last evaluation
  int first_iteration = -1, last_iteration = -1;  ///< the iterations of those evaluations (-1: none)
};
/// The funnel-off runs' exits over [0, horizon] s.
FunnelOffExits CountFunnelOffExits(const std::vector<ExperimentSeedRuns>& runs, int horizon);

/// The funnel-on runs' collisions summed over the seeds and their returns averaged.
TubeSeries PooledTubeSeries(const std::vector<ExperimentSeedRuns>& runs);

}  // namespace safedock::rl
