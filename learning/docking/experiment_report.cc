// The report of `safedock experiment`: its text, series CSVs and figures.
#include "safedock/learning/docking/experiment_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/gnuplot_figure.h"
#include "safedock/learning/docking/tube_claims.h"

namespace safedock::rl {
namespace {

// x, then mean, min and max over the seeds of each series: one CSV for a band figure.
std::string BandCsv(const std::string& x_name, const std::vector<double>& x,
                    const std::vector<std::pair<std::string, std::vector<std::vector<double>>>>& series) {
  std::ostringstream o;
  o << x_name;
  for (const auto& [name, _] : series) o << "," << name << "_mean," << name << "_min," << name << "_max";
  o << "\n";
  for (std::size_t i = 0; i < x.size(); ++i) {
    o << FormatDouble(x[i]);
    for (const auto& [_, runs] : series) {
      double sum = 0.0, lo = INFINITY, hi = -INFINITY;
      for (const auto& r : runs) {
        const double v = i < r.size() ? r[i] : NAN;
        sum += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      o << "," << FormatDouble(sum / static_cast<double>(runs.size())) << "," << FormatDouble(lo) << ","
        << FormatDouble(hi);
    }
    o << "\n";
  }
  return o.str();
}

// A gnuplot figure of the mean (line) and min-max band of each named series in
// `csv` (written by BandCsv; series k occupies columns 2 + 3k .. 4 + 3k).
void BandFigure(const std::string& png, const std::string& csv, const std::vector<std::string>& titles,
                const std::string& title, const std::string& xlabel, const std::string& ylabel, bool band,
                const std::string& key = "top left") {
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c"};
  std::string plot = "set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(png) +
                     "\nset datafile separator ','\nset grid\nset key " + key + "\nset xlabel '" + xlabel +
                     "'\nset ylabel '" + ylabel + "'\nset title '" + title + "'\nplot ";
  for (std::size_t k = 0; k < titles.size(); ++k) {
    const std::string mean = std::to_string(2 + 3 * k), lo = std::to_string(3 + 3 * k), hi = std::to_string(4 + 3 * k);
    const std::string color = kColors[k % 3];
    if (k > 0) plot += ", ";
    if (band) {
      plot += GnuplotQuote(csv) + " using 1:" + lo + ":" + hi + " with filledcurves fc rgb '" + color +
              "' fs transparent solid 0.2 noborder notitle, ";
    }
    plot += GnuplotQuote(csv) + " using 1:" + mean + " with linespoints lw 2 pt 7 ps 0.4 lc rgb '" + color +
            "' title '" + titles[k] + (band ? " (mean, min-max band)" : "") + "'";
  }
  RunGnuplot(plot + "\n", title);
}

std::string VerdictRow(const ClaimVerdict& v) {
  return "| " + v.claim + " | " + v.evidence + " | **" + VerdictName(v.verdict) + "** |\n";
}

// The funnel-off run's diagnostics: exit times, which component leaves first,
// survival per evaluation (all seeds pooled). Writes the CSVs and figures; returns
// the report's section.
std::string Diagnostics(const std::string& dir, const std::vector<ExperimentSeedRuns>& runs, int horizon) {
  const FunnelOffExits exits = CountFunnelOffExits(runs, horizon);
  const std::map<int, int>& first_exit = exits.first_component;
  const std::vector<int>&hist_first = exits.end_first, &hist_last = exits.end_last;
  const int first_it = exits.first_iteration, last_it = exits.last_iteration;
  std::string hist = "end_time_s,episodes_iteration_" + std::to_string(first_it) + ",episodes_iteration_" +
                     std::to_string(last_it) + "\n";
  for (int b = 0; b <= horizon; ++b) {
    hist += std::to_string(b) + "," + std::to_string(hist_first[b]) + "," + std::to_string(hist_last[b]) + "\n";
  }
  WriteFileAtomically(dir + "/funnel_off_exit_times.csv", hist);
  RunGnuplot("set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/funnel_off_exit_times.png") +
                 "\nset datafile separator ','\nset grid\nset style fill solid 0.6\n"
                 "set boxwidth 0.45\nset xrange [-1:" + std::to_string(horizon + 1) + "]\nset yrange [0:*]\nset xlabel 'episode end [s] (60 = survived)'\nset ylabel 'evaluation episodes'\n"
                 "set title 'Without the funnel: when the evaluation episodes end'\nplot " +
                 GnuplotQuote(dir + "/funnel_off_exit_times.csv") + " using ($1-0.22):2 with boxes title 'iteration " +
                 std::to_string(first_it) + "', '' using ($1+0.22):3 with boxes title 'iteration " +
                 std::to_string(last_it) + "'\n",
             "exit-time histogram");
  std::ostringstream md;
  md << "## Diagnostics of the run without the funnel\n\n"
     << "When the evaluation episodes end, before and after training (60 s = the horizon; data: "
        "`funnel_off_exit_times.csv`):\n\n![exit times](funnel_off_exit_times.png)\n\n"
     << "Mean survival time per evaluation: `survival.png` (data: `series_evaluation.csv`, "
        "column off_survival).\n\n![survival](survival.png)\n\n"
     << "Which component of e = y - y_ref leaves its bound first (all evaluation episodes that left the funnel):\n\n"
     << "| component | episodes |\n|---|---|\n";
  static const char* kNames[] = {"x_S", "y_S", "psi_S", "theta1", "theta2", "x_T", "y_T", "psi_T", "psi1"};
  for (const auto& [c, count] : first_exit) {
    md << "| " << c << (c >= 1 && c <= 9 ? std::string(" (") + kNames[c - 1] + ")" : "") << " | " << count << " |\n";
  }
  if (first_exit.empty()) md << "| (none recorded: the continuous test names no component) | |\n";
  return md.str();
}

// The series CSVs and figures of the report (seeds pooled as mean and min-max band).
void WriteSeriesFigures(const std::string& dir, const std::vector<ExperimentSeedRuns>& runs, int episodes) {
  std::vector<std::vector<double>> ret_on, ret_off, viol_on, viol_off, int_on, surv_off;
  for (const ExperimentSeedRuns& r : runs) {
    ret_on.push_back(r.on.Column(r.on.progress, "mean_return"));
    ret_off.push_back(r.off.Column(r.off.progress, "mean_return"));
    viol_on.push_back(r.on.Column(r.on.evaluation, "violations"));
    viol_off.push_back(r.off.Column(r.off.evaluation, "violations"));
    int_on.push_back(r.on.Column(r.on.evaluation, "interventions"));
    surv_off.push_back(r.off.Column(r.off.evaluation, "mean_end_time"));
  }
  const bool band = runs.size() > 1;
  WriteFileAtomically(dir + "/series_return.csv",
                      BandCsv("iteration", runs.front().on.Column(runs.front().on.progress, "iteration"),
                              {{"on_return", ret_on}, {"off_return", ret_off}}));
  WriteFileAtomically(dir + "/series_evaluation.csv",
                      BandCsv("iteration", runs.front().on.Column(runs.front().on.evaluation, "iteration"),
                              {{"off_violations", viol_off},
                               {"on_violations", viol_on},
                               {"on_interventions", int_on},
                               {"off_survival", surv_off}}));
  const std::string ev = dir + "/series_evaluation.csv";
  BandFigure(dir + "/fig2b_return.png", dir + "/series_return.csv", {"with funnel", "without funnel"},
             "Return per iteration (training episodes)", "iteration", "mean episode return", band);
  BandFigure(dir + "/fig3a_violations.png", ev, {"without funnel", "with funnel"},
             "Funnel violations in " + std::to_string(episodes) + " evaluation episodes", "iteration",
             "episodes leaving the funnel", band);
  // Interventions and survival: columns 8-10 and 11-13 of the evaluation CSV.
  const std::string part = dir + "/series_interventions.csv";
  WriteFileAtomically(part, BandCsv("iteration", runs.front().on.Column(runs.front().on.evaluation, "iteration"),
                                    {{"on_interventions", int_on}}));
  BandFigure(dir + "/fig3b_interventions.png", part, {"with funnel"}, "Funnel controller interventions", "iteration",
             "interventions in " + std::to_string(episodes) + " episodes", band);
  const std::string surv = dir + "/series_survival.csv";
  WriteFileAtomically(surv, BandCsv("iteration", runs.front().off.Column(runs.front().off.evaluation, "iteration"),
                                    {{"off_survival", surv_off}}));
  BandFigure(dir + "/survival.png", surv, {"without funnel"}, "Mean survival time of the evaluation episodes",
             "iteration", "mean episode length [s]", band);
}

// Figs. 4a/4b of the first seed's funnel-on run: psi1 of every evaluation episode in its funnel.
void WritePsi1Figures(const std::string& dir, const ExperimentSeedRuns& run) {
  for (const char* which : {"before", "after"}) {
    const std::string csv = run.on.dir + "/psi1_" + which + ".csv";
    std::ifstream in(csv);
    std::string header_line;
    if (!std::getline(in, header_line)) throw std::runtime_error(csv + ": cannot read its header");
    const auto columns = static_cast<std::size_t>(std::count(header_line.begin(), header_line.end(), ',')) + 1;
    std::string plot = "set terminal pngcairo size 1000,550\nset output " +
                       GnuplotQuote(dir + "/fig4" + (std::string(which) == "before" ? "a" : "b") + "_psi1_" + which +
                                    ".png") +
                       "\nset datafile separator ','\nset grid\nset key top right\nset xlabel 't [s]'\nset ylabel "
                       "'psi1 [rad]'\nset title 'psi1 of " +
                       std::to_string(columns - 3) + " episodes " + which + " training, with the funnel bounds'\nplot " +
                       GnuplotQuote(csv) + " using 1:($2-$3):($2+$3) with filledcurves fc rgb '#dde8f5' title 'funnel'";
    for (std::size_t c = 3; c < columns; ++c) {
      plot += ", '' using 1:" + std::to_string(c + 1) + " with lines lw 1 lc rgb '#c0392b' notitle";
    }
    plot += ", '' using 1:2 with lines lw 2 dt 2 lc rgb '#333333' title 'reference'\n";
    RunGnuplot(plot, std::string("Fig. 4 (") + which + ")");
  }
}

std::string ReportHeader(const DockingTrainingConfig& on, const std::vector<std::uint64_t>& seeds, double minutes,
                         int threads, int ranks) {
  std::ostringstream md;
  md << "# safedock experiment: PPO with and without the funnel controller\n\n"
     << "Scenario: " << (on.scenario_file.empty() ? std::string("the paper's (built-in)") : "`" + on.scenario_file + "`")
     << ", reference " << (on.scenario.reference == "paper" ? std::string("the paper's") : "`" + on.scenario.reference + "`")
     << ".\n\n"
     << "Both arms: the same configuration, " << seeds.size() << " training seed(s) per arm (";
  for (std::size_t i = 0; i < seeds.size(); ++i) md << (i ? ", " : "") << seeds[i];
  md << "), " << on.iterations << " iterations of " << on.num_environments * on.steps_per_environment
     << " steps, observation "
     << (on.observation == DockingObservation::kFull ? "full (state, e, e_dot, t/T)" : "the paper's (state)")
     << ", evaluations of " << on.evaluation_episodes << " stochastic episodes every " << on.evaluate_every
     << " iterations. Funnel-exit test without the funnel: **" << FunnelExitTestName(on.exit_test) << "** ("
     << (on.exit_test == FunnelExitTest::kSampledComponents
             ? "the paper's: some component |e_i| > 1/phi at a sampling instant"
             : "the stricter variant: |e| = 1/phi at any instant")
     << "). Wall time " << FormatFixed(minutes, 1) << " min with " << threads << " thread(s)"
     << (ranks > 1 ? " on each of " + std::to_string(ranks) + " MPI ranks" : std::string()) << ".\n"
     << "Settings: `experiment.yaml`; per-run data: `" << (seeds.size() == 1 ? "" : "seed_S/")
     << "funnel_on/`, `funnel_off/` (progress.csv, evaluation.csv, evaluation_episodes.csv, psi1_before.csv, "
        "psi1_after.csv, checkpoints/).\n\n";
  return md.str();
}

// The report's claims table (on the mean series), and one row per seed if several.
std::string ClaimsSection(const std::vector<ClaimVerdict>& verdicts, const std::vector<ExperimentSeedRuns>& runs,
                          const std::vector<ExperimentSeries>& per_seed) {
  std::ostringstream md;
  md << "## The paper's claims\n\n"
     << (runs.size() > 1 ? "Judged on the mean over the seeds of each series (rl::CheckSeedClaims).\n\n" : "")
     << "| claim | numbers | verdict |\n|---|---|---|\n";
  for (const auto& v : verdicts) md << VerdictRow(v);
  if (runs.size() > 1) {
    md << "\nPer seed:\n\n| seed | with funnel | return above | violations fall to zero | interventions fall |\n"
          "|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto v = CheckSeedClaims(per_seed[k]);
      md << "| " << runs[k].seed;
      for (const auto& c : v) md << " | " << VerdictName(c.verdict) << ": " << c.evidence;
      md << " |\n";
    }
  }
  return md.str();
}

// The report's figures section (the PNGs WriteSeriesFigures and WritePsi1Figures write).
std::string FiguresSection(int evaluation_episodes) {
  std::ostringstream md;
  md << "\n## Figures\n\nReturn per iteration (the paper's Fig. 2b; `series_return.csv`):\n\n![return](fig2b_return.png)\n\n"
     << "Violations in " << evaluation_episodes
     << " evaluation episodes (the paper's Fig. 3a; `series_evaluation.csv`):\n\n![violations](fig3a_violations.png)\n\n"
     << "Funnel interventions (the paper's Fig. 3b; `series_interventions.csv`):\n\n![interventions](fig3b_interventions.png)"
     << "\n\npsi1 of the evaluation episodes with the funnel bounds, before and after training (the paper's Figs. 4a, 4b; "
        "first seed, `funnel_on/psi1_*.csv`):\n\n![before](fig4a_psi1_before.png)\n\n![after](fig4b_psi1_after.png)\n\n";
  return md.str();
}

// The funnel's active fraction per evaluation (both arms would be 0 without it: the on
// arm only) and, with a scene, the smallest target distance per evaluation: CSVs and figures.
void WriteTubeFigures(const std::string& dir, const std::vector<ExperimentSeedRuns>& runs, bool clearance) {
  std::vector<std::vector<double>> active, dist_on, dist_off;
  for (const ExperimentSeedRuns& r : runs) {
    active.push_back(r.on.Column(r.on.evaluation, "active_fraction"));
    dist_on.push_back(r.on.Column(r.on.evaluation, "min_target_distance"));
    dist_off.push_back(r.off.Column(r.off.evaluation, "min_target_distance"));
  }
  const bool band = runs.size() > 1;
  const auto iterations = runs.front().on.Column(runs.front().on.evaluation, "iteration");
  WriteFileAtomically(dir + "/series_active_fraction.csv", BandCsv("iteration", iterations, {{"on_active", active}}));
  BandFigure(dir + "/active_fraction.png", dir + "/series_active_fraction.csv", {"with funnel"},
             "Fraction of time the funnel controller acts (alpha > 0), evaluation episodes", "iteration",
             "mean active fraction", band, "top right");
  if (!clearance) return;
  WriteFileAtomically(dir + "/series_target_distance.csv",
                      BandCsv("iteration", iterations, {{"on_distance", dist_on}, {"off_distance", dist_off}}));
  BandFigure(dir + "/target_distance.png", dir + "/series_target_distance.csv", {"with funnel", "without funnel"},
             "Smallest distance to the target over the evaluation episodes (below 0: a collision)", "iteration",
             "distance [m]", band, "bottom left");
}

// The report's section on the funnel's activity and, with a planned scene, on
// collisions and distances (docs/planning.md), with the tube's claims.
std::string TubeSection(const std::vector<ExperimentSeedRuns>& runs, bool clearance) {
  std::ostringstream md;
  const auto active = runs.front().on.Column(runs.front().on.evaluation, "active_fraction");
  md << "\n## Time the funnel is active\n\nMean fraction of time with alpha > 0 in the funnel-on run's evaluation "
        "episodes (first seed): " << FormatFixed(100.0 * active.front(), 1) << " % before training, "
     << FormatFixed(100.0 * active.back(), 1) << " % after (`series_active_fraction.csv`).\n\n"
     << "![active fraction](active_fraction.png)\n";
  if (!clearance) return md.str();
  const auto cell = [&](bool on, bool evaluation, const std::string& name, bool minimum) {
    const PooledColumn p = Pool(runs, on, evaluation, name);
    return minimum ? FormatFixed(p.min, 4) : FormatFixed(p.sum, 0);
  };
  md << "\n## Safety around the planned scene\n\nCollisions and distances are measured against the scene the "
        "reference was planned in (FCL, at the start and every accepted integrator step, all seeds pooled). "
        "An episode without the funnel ends where it leaves the funnel (the paper's protocol), so its collisions are "
        "counted up to that exit; to measure the paper's \"a violation could mean a collision\", every evaluation also "
        "runs the same episodes on to the horizon past their exit, with the same policy.\n\n"
     << "| | with funnel | without funnel |\n|---|---|---|\n";
  for (const auto& [label, evaluation, name, minimum] :
       std::vector<std::tuple<std::string, bool, std::string, bool>>{
           {"training episodes", false, "episodes", false},
           {"colliding training episodes", false, "collisions", false},
           {"smallest distance to the target in training [m]", false, "min_target_distance", true},
           {"evaluation episodes leaving the funnel", true, "violations", false},
           {"colliding evaluation episodes", true, "collisions", false},
           {"smallest distance to the target in evaluations [m]", true, "min_target_distance", true}}) {
    md << "| " << label << " | " << cell(true, evaluation, name, minimum) << " | " << cell(false, evaluation, name, minimum)
       << " |\n";
  }
  md << "| the same evaluation episodes run on to the horizon past their exit: colliding | (no exit) | "
     << cell(false, true, "unstopped_collisions", false) << " |\n"
     << "| ditto: smallest distance to the target [m] | | " << cell(false, true, "unstopped_min_target_distance", true)
     << " |\n";
  const TubeSeries tube = PooledTubeSeries(runs);  // seeds pooled: collisions summed, returns averaged
  md << "\n| claim (funnel-on run) | numbers | verdict |\n|---|---|---|\n";
  for (const auto& v : CheckTubeClaims(tube)) md << VerdictRow(v);
  md << "\nSmallest distance to the target per evaluation (`series_target_distance.csv`):\n\n"
        "![target distance](target_distance.png)\n";
  return md.str();
}

}  // namespace

std::vector<ClaimVerdict> WriteExperimentReport(const std::string& dir, const ExperimentReportSettings& settings,
                                                const std::vector<ExperimentSeedRuns>& runs) {
  const DockingTrainingConfig& on = settings.config;
  const std::vector<ExperimentSeries> per_seed = PerSeedSeries(runs, on.evaluation_episodes);
  const std::vector<ClaimVerdict> verdicts = CheckSeedClaims(MeanSeries(per_seed));
  WriteSeriesFigures(dir, runs, on.evaluation_episodes);
  WritePsi1Figures(dir, runs.front());
  const bool clearance = MeasuresClearance(runs);
  WriteTubeFigures(dir, runs, clearance);
  WriteFileAtomically(dir + "/report.md",
                      ReportHeader(on, settings.seeds, settings.minutes, settings.threads, settings.ranks) +
                          ClaimsSection(verdicts, runs, per_seed) + FiguresSection(on.evaluation_episodes) +
                          TubeSection(runs, clearance) +
                          Diagnostics(dir, runs, static_cast<int>(std::lround(on.scenario.horizon))));
  return verdicts;
}

}  // namespace safedock::rl
