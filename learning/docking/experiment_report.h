#pragma once
/// @file
/// The report of `safedock experiment` (the paper's protocol): report.md with the
/// paper's claims, the series CSVs (seeds pooled as mean and min-max band), the figures
/// (the paper's Figs. 2b, 3a, 3b, 4a, 4b and more) and the funnel-off diagnostics.

#include <cstdint>
#include <string>
#include <vector>

#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/docking/experiment_aggregation.h"
#include "safedock/learning/docking/seed_claims.h"

namespace safedock::rl {

/// How the experiment ran, as its report's first lines say.
struct ExperimentReportSettings {
  DockingTrainingConfig config;      ///< the funnel-on arm's configuration (the off arm differs only there)
  std::vector<std::uint64_t> seeds;  ///< the training seeds, one pair of runs each
  double minutes = 0.0;              ///< wall time of the training
  int threads = 1;                   ///< threads per run (per rank)
  int ranks = 1;                     ///< MPI ranks
};

/// Writes into `dir` the series CSVs, the figures (with gnuplot), the funnel-off
/// diagnostics and report.md of the experiment's `runs` (first seed first). Returns the
/// paper's claims judged on the mean over the seeds (CheckSeedClaims). Throws
/// std::runtime_error if a file or a figure cannot be written.
std::vector<ClaimVerdict> WriteExperimentReport(const std::string& dir, const ExperimentReportSettings& settings,
                                                const std::vector<ExperimentSeedRuns>& runs);

}  // namespace safedock::rl
