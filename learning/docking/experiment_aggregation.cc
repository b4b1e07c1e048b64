#include "safedock/learning/docking/experiment_aggregation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace safedock::rl {

std::vector<double> ExperimentRun::Column(const NumericCsv& table, const std::string& name) const {
  const auto it = std::find(table.header.begin(), table.header.end(), name);
  if (it == table.header.end()) throw std::runtime_error(table.path + ": no column '" + name + "'");
  const auto c = static_cast<std::size_t>(it - table.header.begin());
  std::vector<double> v;
  v.reserve(table.rows.size());
  for (const auto& row : table.rows) v.push_back(row[c]);
  return v;
}

namespace {

// The columns that may hold NaN: not measured (no scene, or no episode ended in the iteration).
const std::vector<std::string> kProgressNaN = {"mean_return", "mean_length", "active_fraction", "collisions",
                                               "min_target_distance"};
const std::vector<std::string> kEvaluationNaN = {"collisions", "min_target_distance", "unstopped_collisions",
                                                 "unstopped_min_target_distance"};
const std::vector<std::string> kEpisodesNaN = {"collided", "min_target_distance"};

}  // namespace

ExperimentRun ParseExperimentRun(const std::string& dir, const std::string& progress_csv,
                                 const std::string& evaluation_csv, const std::string& episodes_csv) {
  ExperimentRun a;
  a.dir = dir;
  a.progress = ParseNumericCsv(progress_csv, dir + "/progress.csv", {}, kProgressNaN);
  a.evaluation = ParseNumericCsv(evaluation_csv, dir + "/evaluation.csv", {}, kEvaluationNaN);
  a.episodes = ParseNumericCsv(episodes_csv, dir + "/evaluation_episodes.csv", {}, kEpisodesNaN);
  a.progress_text = progress_csv;
  a.evaluation_text = evaluation_csv;
  a.episodes_text = episodes_csv;
  return a;
}

ExperimentRun ExperimentRunOf(const DockingTrainingRun& run, const std::string& dir) {
  return ParseExperimentRun(dir, run.progress_csv(), run.evaluation_csv(), run.evaluation_episodes_csv());
}

ArmSeries ArmSeriesOf(const ExperimentRun& a) {
  ArmSeries s;
  s.mean_return = a.Column(a.progress, "mean_return");
  s.training_violations = a.Column(a.progress, "violations");
  for (double it : a.Column(a.evaluation, "iteration")) s.evaluation_iteration.push_back(static_cast<int>(it));
  s.evaluation_violations = a.Column(a.evaluation, "violations");
  s.evaluation_interventions = a.Column(a.evaluation, "interventions");
  return s;
}

std::vector<ExperimentSeries> PerSeedSeries(const std::vector<ExperimentSeedRuns>& runs, int evaluation_episodes) {
  std::vector<ExperimentSeries> per_seed;
  for (const ExperimentSeedRuns& r : runs) {
    ExperimentSeries s;
    s.funnel_on = ArmSeriesOf(r.on);
    s.funnel_off = ArmSeriesOf(r.off);
    s.evaluation_episodes = evaluation_episodes;
    per_seed.push_back(std::move(s));
  }
  return per_seed;
}

std::vector<double> MeanOf(const std::vector<std::vector<double>>& xs) {
  std::size_t n = xs.front().size();
  for (const auto& x : xs) n = std::min(n, x.size());
  std::vector<double> m(n, 0.0);
  for (const auto& x : xs) {
    for (std::size_t i = 0; i < n; ++i) m[i] += x[i] / static_cast<double>(xs.size());
  }
  return m;
}

ExperimentSeries MeanSeries(const std::vector<ExperimentSeries>& per_seed) {
  ExperimentSeries m = per_seed.front();
  const auto mean_of = [&](auto arm, auto field) {
    std::vector<std::vector<double>> xs;
    for (const auto& s : per_seed) xs.push_back(s.*arm.*field);
    return MeanOf(xs);
  };
  using A = ArmSeries;
  using E = ExperimentSeries;
  for (auto arm : {&E::funnel_on, &E::funnel_off}) {
    A& out = m.*arm;
    out.mean_return = mean_of(arm, &A::mean_return);
    out.training_violations = mean_of(arm, &A::training_violations);
    out.evaluation_violations = mean_of(arm, &A::evaluation_violations);
    out.evaluation_interventions = mean_of(arm, &A::evaluation_interventions);
    out.evaluation_iteration.resize(out.evaluation_violations.size());
  }
  return m;
}

PooledColumn Pool(const std::vector<ExperimentSeedRuns>& runs, bool on, bool evaluation, const std::string& name) {
  PooledColumn p;
  for (const ExperimentSeedRuns& r : runs) {
    const ExperimentRun& a = on ? r.on : r.off;
    for (double x : a.Column(evaluation ? a.evaluation : a.progress, name)) {
      if (!std::isfinite(x)) continue;
      p.sum += x;
      p.min = std::min(p.min, x);
    }
  }
  return p;
}

bool MeasuresClearance(const std::vector<ExperimentSeedRuns>& runs) {
  const ExperimentRun& on = runs.front().on;
  const auto c = on.Column(on.evaluation, "collisions");
  return !c.empty() && std::isfinite(c.front());
}

FunnelOffExits CountFunnelOffExits(const std::vector<ExperimentSeedRuns>& runs, int horizon) {
  FunnelOffExits x;
  x.end_first.assign(static_cast<std::size_t>(horizon) + 1, 0);
  x.end_last = x.end_first;
  for (const ExperimentSeedRuns& r : runs) {
    const ExperimentRun& off = r.off;
    const auto it = off.Column(off.episodes, "iteration"), end = off.Column(off.episodes, "end_time");
    const auto viol = off.Column(off.episodes, "violated"), comp = off.Column(off.episodes, "exit_component");
    if (it.empty()) continue;
    x.first_iteration = static_cast<int>(it.front());
    x.last_iteration = static_cast<int>(it.back());
    for (std::size_t k = 0; k < it.size(); ++k) {
      if (viol[k] > 0.5 && comp[k] > 0.5) ++x.first_component[static_cast<int>(comp[k])];
      const auto bin = static_cast<std::size_t>(std::clamp(std::floor(end[k]), 0.0, double(horizon)));
      if (static_cast<int>(it[k]) == x.first_iteration) ++x.end_first[bin];
      if (static_cast<int>(it[k]) == x.last_iteration) ++x.end_last[bin];
    }
  }
  return x;
}

TubeSeries PooledTubeSeries(const std::vector<ExperimentSeedRuns>& runs) {
  TubeSeries tube;
  std::vector<std::vector<double>> returns;
  for (const ExperimentSeedRuns& r : runs) {
    const auto train = r.on.Column(r.on.progress, "collisions"), eval = r.on.Column(r.on.evaluation, "collisions");
    tube.training_collisions.resize(std::max(tube.training_collisions.size(), train.size()), 0.0);
    tube.evaluation_collisions.resize(std::max(tube.evaluation_collisions.size(), eval.size()), 0.0);
    for (std::size_t i = 0; i < train.size(); ++i) tube.training_collisions[i] += train[i];
    for (std::size_t i = 0; i < eval.size(); ++i) tube.evaluation_collisions[i] += eval[i];
    returns.push_back(r.on.Column(r.on.progress, "mean_return"));
  }
  tube.mean_return = MeanOf(returns);
  tube.training_collisions.resize(tube.mean_return.size());
  return tube;
}

}  // namespace safedock::rl
