#include "safedock/diagrams/docking/verification_report.h"

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/gnuplot_figure.h"
#include "safedock/diagrams/docking/docking_verification.h"

namespace safedock {

namespace {

// The replay folder's name of the worst episode `rank` (from 0) of a class.
std::string WorstName(const StressClassReport& report, std::size_t rank) {
  return std::string(StressClassName(report.stress)) + "_" + std::to_string(rank + 1);
}

// `v` with `decimals` decimals; a value that rounds to zero is written 0 (not -0.0000).
std::string F(double v, int decimals = 4) {
  return std::abs(v) < 0.5 * std::pow(10.0, -decimals) ? FormatFixed(0.0, decimals) : FormatFixed(v, decimals);
}

// A number for a table cell: fixed for moderate values, shortest form for huge ones.
std::string Cell(double v, int decimals) { return std::abs(v) < 1e6 ? F(v, decimals) : FormatForMessage(v, 3); }

std::string QuantileCells(const std::vector<double>& q) {
  if (q.size() != 5) return "-";
  return F(q[1]) + " / " + F(q[3]) + " / " + F(q[4]);
}

std::string VerdictTable(const std::vector<StressClassReport>& reports, const std::vector<StressClassSummary>& sums) {
  std::string md =
      "| class | episodes | violations | measured exits | max\\|e1\\| p50 / p99 / max | max\\|e2\\| p50 / p99 / max | "
      "min margin 1 - max\\|e2\\| | peak funnel demand | mean interventions | time [s] |\n"
      "|---|---:|---:|---:|---|---|---:|---:|---:|---:|\n";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    const StressClassSummary& s = sums[c];
    md += "| " + std::string(StressClassName(reports[c].stress)) + " | " + std::to_string(s.episodes) + " | " +
          std::to_string(s.violations) + " | " + std::to_string(s.measured_exits) + " | " +
          QuantileCells(s.e1_quantiles) + " | " + QuantileCells(s.e2_quantiles) + " | " + F(s.min_margin) + " | " +
          Cell(s.peak_correction, 3) + " | " + F(s.mean_interventions, 2) + " | " + F(reports[c].wall_time_s, 1) + " |\n";
  }
  md += "\nThe peak funnel demand is the largest |u - u_rl| the filter asked for, before the actuators "
        "(under saturation it grows without bound near the boundary).\n\n";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    md += "- **" + std::string(StressClassName(reports[c].stress)) + "**: " + sums[c].verdict + "\n";
  }
  return md + "\n";
}

std::string LevelTables(const std::vector<StressClassReport>& reports, const std::vector<StressClassSummary>& sums) {
  std::string md;
  for (std::size_t c = 0; c < reports.size(); ++c) {
    if (sums[c].levels.empty()) continue;
    const bool saturation = reports[c].stress == StressClass::kSaturation;
    md += std::string("### ") + (saturation ? "Saturation: the plant input clipped at k times the RL bound\n\n"
                                            : "Noise: sigma on y [m, rad] and on y_dot [m/s, rad/s]\n\n");
    md += std::string("| ") + (saturation ? "k" : "sigma") +
          " | episodes | violations | measured exits | largest max\\|e2\\| |\n|---:|---:|---:|---:|---:|\n";
    for (const auto& l : sums[c].levels) {
      md += "| " + FormatDouble(l.level) + " | " + std::to_string(l.episodes) + " | " + std::to_string(l.violations) +
            " | " + std::to_string(l.measured_exits) + " | " + F(l.max_e2) + " |\n";
    }
    md += "\n";
  }
  return md;
}

std::string WorstList(const std::string& dir, const std::vector<StressClassReport>& reports) {
  std::string md = "## The worst episodes\n\nEach folder holds the episode's scenario, seed and policy; "
                   "`safedock simulate --replay` runs it again and checks that it is reproduced bit for bit.\n\n";
  for (const StressClassReport& r : reports) {
    for (std::size_t k = 0; k < r.worst.size(); ++k) {
      const DockingEpisodeResult& x = r.worst_results[k];
      const std::string name = WorstName(r, k);
      md += "- `" + name + "`: max|e1| " + F(x.max_e1_norm) + ", max|e2| " + F(x.max_e2_norm) +
            (std::isnan(r.worst[k].level) ? "" : ", level " + FormatDouble(r.worst[k].level)) +
            (TrueErrorLeftFunnel(x) ? ", **the error left the funnel**" : "") +
            (MeasuredErrorLeftFunnel(x) ? ", **the measured error left the funnel**" : "") +
            ": `safedock simulate --replay " + dir + "/worst/" + name + "`\n";
    }
  }
  return md + "\n";
}

const char* kClassText =
    "## The classes\n\n"
    "- **random**: uniformly random actions in the RL box, the paper's initial state.\n"
    "- **greedy**: at every sample (every 0.1 s) the bounded action that maximises d/dt |e2|^2 through the nominal "
    "model's input matrix (bang-bang), from initial errors drawn inside the funnel (|e1(0)| < 0.5).\n"
    "- **search**: cross-entropy searches over piecewise-constant action sequences (one action per policy period) "
    "maximising max(|e1|, |e2|); every candidate counts as an episode.\n"
    "- **mismatch**: random actions; each plant parameter (masses, box edges, link radius and lengths, shoulder "
    "offset) drawn in +-20 % of the paper's; the controllers keep the nominal model.\n"
    "- **saturation**: random actions; each element of the combined input clipped at k times its RL bound.\n"
    "- **noise**: random actions; Gaussian noise held for 0.05 s on the y and y_dot the filter and the policy "
    "read; the funnel is judged on the true error.\n\n"
    "A *violation* is the true error leaving the funnel (|e1| or |e2| reaching 1). A *measured exit* is the "
    "filter's noisy error doing so while the true error stays inside: the funnel law is undefined there and "
    "the run stops. Both break the guarantee.\n\n";

}  // namespace

std::string VerificationReportMarkdown(const VerificationRunSettings& o, const DockingScenario& scenario,
                                       const std::vector<StressClassReport>& reports,
                                       const std::vector<StressClassSummary>& sums) {
  double wall = 0.0;
  for (const StressClassReport& r : reports) wall += r.wall_time_s;
  std::string md = "# safedock verify\n\n";
  md += "Safety filter **" + scenario.safety_filter.kind +
        "**, scenario " + (o.config.empty() ? "the paper's" : "`" + o.config + "`") + ", " + std::to_string(o.episodes) +
        " episodes per class, seed " + std::to_string(o.seed) + ", " + std::to_string(o.threads) + " thread(s), " +
        F(wall, 1) + " s in all.\n\n## Verdicts\n\n";
  md += VerdictTable(reports, sums);
  md += "## Figures\n\n![max |e2| per class](max_e2_cdf.png)\n\n";
  bool levels = false, search = false;
  for (const StressClassReport& r : reports) {
    levels |= r.stress == StressClass::kSaturation || r.stress == StressClass::kNoise;
    search |= r.stress == StressClass::kSearch;
  }
  if (levels) md += "![violations and max |e2| against the level](levels.png)\n\n";
  if (search) md += "![the searches' progress](search.png)\n\n";
  md += LevelTables(reports, sums) + WorstList(o.out_dir, reports) + kClassText;
  return md;
}

namespace {

void WriteLevelData(const std::string& dir, const std::vector<StressClassReport>& reports,
                    const std::vector<StressClassSummary>& sums) {
  std::string csv = "class,level,episodes,violations,measured_exits,max_e2_norm\n";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    for (const auto& l : sums[c].levels) {
      csv += std::string(StressClassName(reports[c].stress)) + "," + FormatDouble(l.level) + "," +
             std::to_string(l.episodes) + "," + std::to_string(l.violations) + "," + std::to_string(l.measured_exits) +
             "," + FormatDouble(l.max_e2) + "\n";
    }
  }
  WriteFileAtomically(dir + "/levels.csv", csv);
  std::string search = "search,generation,best_max_e_norm\n";
  for (const StressClassReport& r : reports) {
    for (std::size_t s = 0; s < r.search_progress.size(); ++s) {
      for (std::size_t g = 0; g < r.search_progress[s].size(); ++g) {
        search += std::to_string(s) + "," + std::to_string(g + 1) + "," + FormatDouble(r.search_progress[s][g]) + "\n";
      }
    }
  }
  WriteFileAtomically(dir + "/search.csv", search);
}

std::string LevelPanel(const std::string& levels_csv, const std::string& name, const std::string& xlabel, bool logx) {
  const std::string pick = "(strcol(1) eq '" + name + "' ? column(2) : 1/0)";
  return std::string(logx ? "set logscale x\n" : "unset logscale x\n") + "set xlabel '" + xlabel +
         "'\nset ylabel 'fraction / |e2|'\nset yrange [0:1.1]\nset title '" + name + "'\nplot " + levels_csv +
         " using " + pick + ":((column(4)+column(5))/column(3)) with linespoints lw 2 pt 7 title 'left the funnel', '' using " +
         pick + ":6 with linespoints lw 2 pt 5 title 'largest max|e2|', 1 with lines dt 2 lc rgb '#888888' notitle\n";
}

}  // namespace

void PlotVerification(const std::string& dir, const std::vector<StressClassReport>& reports,
                      const std::vector<StressClassSummary>& sums) {
  WriteLevelData(dir, reports, sums);
  const std::string episodes = GnuplotQuote(dir + "/episodes.csv");
  std::string cdf = "set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/max_e2_cdf.png") +
                    "\nset datafile separator ','\nset key top left\nset grid\nset xlabel 'max over the episode of |e2|'\n"
                    "set ylabel 'fraction of episodes'\nset xrange [0:1.05]\nset yrange [0:1.02]\n"
                    "set title 'Distribution of max |e2| per class (the funnel is |e2| < 1)'\nplot ";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    const std::string name = StressClassName(reports[c].stress);
    cdf += std::string(c ? ", " : "") + episodes + " using (strcol(1) eq '" + name +
           "' ? column(6) : 1/0):(1.0) smooth cnormal lw 2 title '" + name + "'";
  }
  RunGnuplot(cdf + "\n", "the max |e2| figure");
  const std::string levels = GnuplotQuote(dir + "/levels.csv");
  std::string panels = "set terminal pngcairo size 1100,450\nset output " + GnuplotQuote(dir + "/levels.png") +
                       "\nset datafile separator ','\nset grid\nset key bottom right\nset multiplot layout 1,2\n";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    if (reports[c].stress == StressClass::kSaturation) panels += LevelPanel(levels, "saturation", "k (input limit / RL bound)", false);
    if (reports[c].stress == StressClass::kNoise) panels += LevelPanel(levels, "noise", "sigma", true);
  }
  if (panels.find("plot") != std::string::npos) RunGnuplot(panels + "unset multiplot\n", "the levels figure");
  for (const StressClassReport& r : reports) {
    if (r.search_progress.empty()) continue;
    RunGnuplot("set terminal pngcairo size 900,450\nset output " + GnuplotQuote(dir + "/search.png") +
                   "\nset datafile separator ','\nset grid\nset xlabel 'generation'\nset ylabel 'best max(|e1|, |e2|)'\n"
                   "set title 'Cross-entropy searches: the best episode of each generation'\nplot " +
                   GnuplotQuote(dir + "/search.csv") + " using 2:3:1 with linespoints lc variable pt 7 notitle, 1 with lines dt 2 lc rgb '#888888' notitle\n",
               "the search figure");
  }
}

namespace {

using Json = nlohmann::ordered_json;

Json LevelsJson(const StressClassSummary& s) {
  Json levels = Json::array();
  for (const auto& l : s.levels) {
    levels.push_back({{"level", l.level}, {"episodes", l.episodes}, {"violations", l.violations},
                      {"measured_exits", l.measured_exits}, {"max_e2_norm", l.max_e2}});
  }
  return levels;
}

Json WorstJson(const StressClassReport& report) {
  Json worst = Json::array();
  for (std::size_t k = 0; k < report.worst.size(); ++k) {
    const DockingEpisodeResult& r = report.worst_results[k];
    worst.push_back({{"replay", "worst/" + WorstName(report, k)},
                     {"seed", report.worst[k].seed},
                     {"level", report.worst[k].level},  // NaN (no level) is written as null
                     {"max_e1_norm", r.max_e1_norm},
                     {"max_e2_norm", r.max_e2_norm},
                     {"left_funnel", TrueErrorLeftFunnel(r) || MeasuredErrorLeftFunnel(r)},
                     {"message", r.violation_message}});
  }
  return worst;
}

Json ClassJson(const StressClassReport& report, const StressClassSummary& s) {
  return {{"class", StressClassName(report.stress)},
          {"episodes", s.episodes},
          {"violations", s.violations},
          {"measured_exits", s.measured_exits},
          {"verdict", s.verdict},
          {"max_e1_norm_quantiles", s.e1_quantiles},
          {"max_e2_norm_quantiles", s.e2_quantiles},
          {"min_margin", s.min_margin},
          {"min_margin_e1", s.min_margin_e1},
          {"peak_funnel_input", s.peak_correction},
          {"mean_interventions", s.mean_interventions},
          {"episodes_with_interventions", s.episodes_with_interventions},
          {"levels", LevelsJson(s)},
          {"worst", WorstJson(report)},
          {"search_progress", report.search_progress},
          {"wall_time_s", report.wall_time_s}};
}

}  // namespace

std::string VerificationSummaryJson(const VerificationRunSettings& o, const DockingScenario& scenario,
                                    const std::vector<StressClassReport>& reports,
                                    const std::vector<StressClassSummary>& sums) {
  Json classes = Json::array();
  for (std::size_t c = 0; c < reports.size(); ++c) classes.push_back(ClassJson(reports[c], sums[c]));
  const Json summary = {
      {"command", "verify"},
      {"filter", scenario.safety_filter.kind},
      {"config", o.config.empty() ? "(the paper's scenario)" : o.config},
      {"episodes_per_class", o.episodes},
      {"seed", o.seed},
      {"quantiles", "min, 50 %, 90 %, 99 %, max (nearest rank)"},
      {"note", "violations: the true error left the funnel (|e1| or |e2| reached 1); measured_exits: the filter's "
               "measured (noisy) error did, where the funnel law is undefined; min_margin = 1 - max |e2|"},
      {"classes", classes}};
  return summary.dump(2) + "\n";
}

std::string VerificationEpisodesCsv(const std::vector<StressClassReport>& reports) {
  std::string csv = "class,index,level,seed,max_e1_norm,max_e2_norm,violated,measured_exit,peak_funnel_input,"
                    "interventions,end_time\n";
  for (const StressClassReport& report : reports) {
    for (std::size_t k = 0; k < report.results.size(); ++k) {
      const DockingEpisodeResult& r = report.results[k];
      csv += std::string(StressClassName(report.stress)) + "," + std::to_string(k) + "," +
             (std::isnan(report.levels[k]) ? "" : FormatDouble(report.levels[k])) + "," + std::to_string(r.seed) +
             "," + FormatDouble(r.max_e1_norm) + "," + FormatDouble(r.max_e2_norm) + "," +
             (TrueErrorLeftFunnel(r) ? "1" : "0") + "," + (MeasuredErrorLeftFunnel(r) ? "1" : "0") + "," +
             FormatDouble(r.peak_correction) + "," + std::to_string(r.onsets.size()) + "," +
             FormatDouble(r.end_time) + "\n";
    }
  }
  return csv;
}


void WriteVerificationReport(const std::string& dir, const VerificationRunSettings& run,
                             const DockingScenario& scenario, const std::vector<StressClassReport>& reports,
                             const std::vector<StressClassSummary>& sums) {
  for (const StressClassReport& r : reports) {
    for (std::size_t k = 0; k < r.worst.size(); ++k) {
      WriteVerificationEpisode(dir + "/worst/" + WorstName(r, k), r.worst[k], r.worst_results[k]);
    }
  }
  WriteFileAtomically(dir + "/episodes.csv", VerificationEpisodesCsv(reports));
  WriteFileAtomically(dir + "/summary.json", VerificationSummaryJson(run, scenario, reports, sums));
  PlotVerification(dir, reports, sums);
  WriteFileAtomically(dir + "/report.md", VerificationReportMarkdown(run, scenario, reports, sums));
}

bool ContractCoversStressClass(const SafetyContract& contract, StressClass stress) {
  if (!contract.guarded || !contract.bounds_e1) return false;
  if (stress == StressClass::kSaturation || stress == StressClass::kNoise) return false;
  return stress != StressClass::kMismatch || contract.model_free;
}

}  // namespace safedock
