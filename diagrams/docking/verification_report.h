#pragma once
/// @file
/// The results folder of a verification (`safedock verify`): report.md, summary.json,
/// episodes.csv, the figures and the replay folders of the worst episodes.

#include <cstdint>
#include <string>
#include <vector>

#include "safedock/diagrams/docking/docking_verification.h"
#include "safedock/diagrams/docking/safety_layer.h"

namespace safedock {

/// The settings a verification report names (its first lines and summary.json).
struct VerificationRunSettings {
  std::string config;          ///< the scenario YAML; empty: the paper's scenario
  int episodes = 0;            ///< per class
  std::uint64_t seed = 0;      ///< every episode's seed derives from it
  int threads = 1;             ///< episodes run in parallel (per rank)
  std::string out_dir;         ///< the folder as the user named it (the replay commands use it)
};

/// report.md: the verdict table, figures, level tables, the worst episodes with their
/// replay commands, and what the classes are.
std::string VerificationReportMarkdown(const VerificationRunSettings& run, const DockingScenario& scenario,
                                       const std::vector<StressClassReport>& reports,
                                       const std::vector<StressClassSummary>& summaries);

/// summary.json: the settings and, per class, its counts, quantiles, levels and worst episodes.
std::string VerificationSummaryJson(const VerificationRunSettings& run, const DockingScenario& scenario,
                                    const std::vector<StressClassReport>& reports,
                                    const std::vector<StressClassSummary>& summaries);

/// episodes.csv: one row per episode, the data behind the figures.
std::string VerificationEpisodesCsv(const std::vector<StressClassReport>& reports);

/// Writes DIR/levels.csv, DIR/search.csv and the figures max_e2_cdf.png, levels.png
/// (saturation, noise) and search.png with gnuplot (reads DIR/episodes.csv, written before).
void PlotVerification(const std::string& dir, const std::vector<StressClassReport>& reports,
                      const std::vector<StressClassSummary>& summaries);

/// Writes the whole results folder DIR: worst/<class>_<rank>/ (replay folders),
/// episodes.csv, summary.json, the figures (PlotVerification) and report.md. Throws
/// std::runtime_error if a file or a figure cannot be written.
void WriteVerificationReport(const std::string& dir, const VerificationRunSettings& run,
                             const DockingScenario& scenario, const std::vector<StressClassReport>& reports,
                             const std::vector<StressClassSummary>& summaries);

/// Whether the filter's contract covers the class: a filter that bounds |e1| promises it
/// for exact measurements and unsaturated inputs (random, greedy, search), and under a
/// model mismatch if its guarantee is model-free (the funnel's high-gain property);
/// saturation and noise stress every filter of today beyond its assumptions
/// (docs/verification.md).
bool ContractCoversStressClass(const SafetyContract& contract, StressClass stress);

}  // namespace safedock
