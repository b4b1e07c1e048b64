// SummarizeStressClass: a class's violations, quantiles, margins and verdict.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "safedock/common/format.h"
#include "safedock/diagrams/docking/docking_verification.h"

namespace safedock {

namespace {

// min, 50 %, 90 %, 99 %, max of `values` by nearest rank (empty for no values).
std::vector<double> Quantiles(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const auto n = static_cast<double>(values.size());
  std::vector<double> q;
  for (const double p : {0.0, 0.5, 0.9, 0.99, 1.0}) {
    const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * n)));
    q.push_back(values[rank - 1]);
  }
  return q;
}

std::vector<StressClassSummary::Level> LevelTable(const StressClassReport& report) {
  std::map<double, StressClassSummary::Level> by_level;
  for (std::size_t k = 0; k < report.results.size(); ++k) {
    if (std::isnan(report.levels[k])) continue;
    StressClassSummary::Level& l = by_level[report.levels[k]];
    const DockingEpisodeResult& r = report.results[k];
    l.level = report.levels[k];
    ++l.episodes;
    l.violations += TrueErrorLeftFunnel(r);
    l.measured_exits += MeasuredErrorLeftFunnel(r);
    l.max_e2 = std::max(l.max_e2, r.max_e2_norm);
  }
  std::vector<StressClassSummary::Level> levels;
  for (const auto& [level, l] : by_level) levels.push_back(l);
  return levels;
}

std::string Failed(int failures, int episodes) {
  return std::to_string(failures) + " of " + std::to_string(episodes) + " episodes left the funnel";
}

// The verdict of a class swept over levels. Saturation is worse for smaller k, noise for
// larger sigma: the guarantee holds from the mildest level to the first one that fails.
std::string LevelVerdict(StressClass stress, const std::vector<StressClassSummary::Level>& levels) {
  const bool saturation = stress == StressClass::kSaturation;
  const std::string symbol = saturation ? "k" : "sigma";
  std::vector<StressClassSummary::Level> mild_first = levels;
  if (saturation) std::reverse(mild_first.begin(), mild_first.end());
  std::size_t holds = 0;  // levels that hold, from the mildest
  while (holds < mild_first.size() && mild_first[holds].violations + mild_first[holds].measured_exits == 0) ++holds;
  if (holds == mild_first.size()) return "holds at every level (" + symbol + " = " +
                                         FormatDouble(levels.front().level) + " .. " + FormatDouble(levels.back().level) + ")";
  const StressClassSummary::Level& broken = mild_first[holds];
  if (holds == 0) {
    return "broken at every level (at the mildest, " + symbol + " = " + FormatDouble(broken.level) + ": " +
           Failed(broken.violations + broken.measured_exits, broken.episodes) + ")";
  }
  return "broken at " + symbol + " = " + FormatDouble(broken.level) + " (" +
         Failed(broken.violations + broken.measured_exits, broken.episodes) + "); holds for " + symbol +
         (saturation ? " >= " : " <= ") + FormatDouble(mild_first[holds - 1].level);
}

}  // namespace

StressClassSummary SummarizeStressClass(const StressClassReport& report) {
  StressClassSummary s;
  s.episodes = static_cast<int>(report.results.size());
  std::vector<double> e1, e2;
  int interventions = 0;
  for (const DockingEpisodeResult& r : report.results) {
    s.violations += TrueErrorLeftFunnel(r);
    s.measured_exits += MeasuredErrorLeftFunnel(r);
    e1.push_back(r.max_e1_norm);
    e2.push_back(r.max_e2_norm);
    s.peak_correction = std::max(s.peak_correction, r.peak_correction);
    interventions += static_cast<int>(r.onsets.size());
    s.episodes_with_interventions += !r.onsets.empty();
  }
  s.e1_quantiles = Quantiles(e1);
  s.e2_quantiles = Quantiles(e2);
  s.min_margin = s.e2_quantiles.empty() ? 1.0 : 1.0 - s.e2_quantiles.back();
  s.min_margin_e1 = s.e1_quantiles.empty() ? 1.0 : 1.0 - s.e1_quantiles.back();
  s.mean_interventions = s.episodes > 0 ? static_cast<double>(interventions) / s.episodes : 0.0;
  s.levels = LevelTable(report);
  if (!s.levels.empty()) {
    s.verdict = LevelVerdict(report.stress, s.levels);
  } else {
    const int failures = s.violations + s.measured_exits;
    const bool e2 = report.results.empty() || GuaranteesE2(report.results.front().filter);
    s.verdict = failures > 0 ? "broken: " + Failed(failures, s.episodes)
                             : "holds (margin " + FormatFixed(e2 ? s.min_margin : s.min_margin_e1, 4) +
                                   (e2 ? ")" : " in |e1|; the filter does not bound |e2|)");
  }
  return s;
}

}  // namespace safedock
