#pragma once
/// @file
/// report.md and the figures of `safedock verify`.

#include <string>
#include <vector>

#include "safedock/diagrams/docking/docking_verification.h"
#include "verify_command.h"

namespace safedock::apps {

/// report.md: the verdict table, figures, level tables, the worst episodes with their
/// replay commands, and what the classes are.
std::string VerifyReportMarkdown(const VerifyOptions& options, const DockingScenario& scenario,
                                 const std::vector<StressClassReport>& reports,
                                 const std::vector<StressClassSummary>& summaries);

/// Writes DIR/levels.csv, DIR/search.csv and the figures max_e2_cdf.png, levels.png
/// (saturation, noise) and search.png (reads DIR/episodes.csv, written before).
void PlotVerification(const std::string& dir, const std::vector<StressClassReport>& reports,
                      const std::vector<StressClassSummary>& summaries);

}  // namespace safedock::apps
