// The experiment's aggregation (learning/docking/experiment_aggregation.h) on tables
// written by hand, against sums, means and counts done by hand.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "safedock/learning/docking/experiment_aggregation.h"

namespace safedock::rl {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

NumericCsv Table(const std::string& path, std::vector<std::string> header, std::vector<std::vector<double>> rows) {
  NumericCsv t;
  t.path = path;
  t.header = std::move(header);
  t.rows = std::move(rows);
  return t;
}

// A run of two iterations and two evaluations (0 and 2), two episodes each.
ExperimentRun Run(double shift, double collisions) {
  ExperimentRun r;
  r.dir = "run";
  r.progress = Table("run/progress.csv", {"iteration", "mean_return", "violations", "collisions"},
                     {{1, -10 + shift, 2, collisions}, {2, -5 + shift, 1, kNaN}});
  r.evaluation = Table("run/evaluation.csv", {"iteration", "violations", "interventions", "collisions"},
                       {{0, 4, 10 + shift, collisions}, {2, 1, 6, 0}});
  r.episodes = Table("run/evaluation_episodes.csv", {"iteration", "end_time", "violated", "exit_component"},
                     {{0, 12.7, 1, 4}, {0, 60, 0, 0}, {2, 33.2, 1, 9}, {2, 60, 0, 0}});
  return r;
}

TEST_CASE("MeanSeries: each arm's series averaged over the seeds, and PerSeedSeries reads them by column") {
  const std::vector<ExperimentSeedRuns> runs = {{0, Run(0, 1), Run(2, 0)}, {1, Run(4, 3), Run(6, 0)}};
  const auto per_seed = PerSeedSeries(runs, 2);
  REQUIRE(per_seed.size() == 2);
  CHECK(per_seed[1].funnel_on.mean_return == std::vector<double>{-6, -1});
  CHECK(per_seed[0].funnel_off.evaluation_iteration == std::vector<int>{0, 2});
  const ExperimentSeries mean = MeanSeries(per_seed);
  CHECK(mean.funnel_on.mean_return == std::vector<double>{-8, -3});   // (-10 + -6) / 2, (-5 + -1) / 2
  CHECK(mean.funnel_off.mean_return == std::vector<double>{-6, -1});  // (-8 + -4) / 2, (-3 + 1) / 2
  CHECK(mean.funnel_on.evaluation_interventions == std::vector<double>{12, 6});
  CHECK(mean.evaluation_episodes == 2);
  CHECK(MeanOf({{1, 2, 3}, {3, 4}}) == std::vector<double>{2, 3});  // the shortest length wins
}

TEST_CASE("Pool sums a column's finite values over the seeds and finds their minimum") {
  const std::vector<ExperimentSeedRuns> runs = {{0, Run(0, 1), Run(0, 0)}, {1, Run(0, 3), Run(0, 0)}};
  const PooledColumn training = Pool(runs, true, false, "collisions");  // 1, NaN, 3, NaN
  CHECK(training.sum == 4);
  CHECK(training.min == 1);
  const PooledColumn evaluation = Pool(runs, true, true, "violations");  // 4, 1, 4, 1
  CHECK(evaluation.sum == 10);
  CHECK(evaluation.min == 1);
  CHECK(MeasuresClearance(runs));
  const std::vector<ExperimentSeedRuns> unmeasured = {{0, Run(0, kNaN), Run(0, kNaN)}};
  CHECK_FALSE(MeasuresClearance(unmeasured));
  CHECK_THROWS_WITH(Pool(runs, false, true, "nothing"), "run/evaluation.csv: no column 'nothing'");
}

TEST_CASE("CountFunnelOffExits: the exit components and the end-time histograms of the first and last evaluation") {
  const std::vector<ExperimentSeedRuns> runs = {{0, Run(0, 0), Run(0, 0)}, {1, Run(0, 0), Run(0, 0)}};
  const FunnelOffExits x = CountFunnelOffExits(runs, 60);
  CHECK(x.first_iteration == 0);
  CHECK(x.last_iteration == 2);
  CHECK(x.first_component == std::map<int, int>{{4, 2}, {9, 2}});
  REQUIRE(x.end_first.size() == 61);
  CHECK(x.end_first[12] == 2);  // 12.7 s, floored, in both seeds
  CHECK(x.end_first[60] == 2);
  CHECK(x.end_last[33] == 2);
  CHECK(x.end_last[60] == 2);
  int total = 0;
  for (int n : x.end_first) total += n;
  CHECK(total == 4);
}

TEST_CASE("PooledTubeSeries: the funnel-on runs' collisions summed, their returns averaged") {
  const std::vector<ExperimentSeedRuns> runs = {{0, Run(0, 1), Run(0, 7)}, {1, Run(2, 3), Run(0, 7)}};
  const TubeSeries tube = PooledTubeSeries(runs);
  CHECK(tube.mean_return == std::vector<double>{-9, -4});
  CHECK(tube.evaluation_collisions == std::vector<double>{4, 0});
  REQUIRE(tube.training_collisions.size() == 2);
  CHECK(tube.training_collisions[0] == 4);
  CHECK(std::isnan(tube.training_collisions[1]));  // not measured in that iteration: NaN stays NaN
}

TEST_CASE("ParseExperimentRun reads a run's tables from memory, NaN where not measured, errors naming the table") {
  const ExperimentRun run = ParseExperimentRun("runs/on", "iteration,mean_return,collisions\n1,-3.5,nan\n",
                                               "iteration,violations,collisions\n0,2,nan\n",
                                               "iteration,end_time,violated,exit_component\n0,60,0,0\n");
  CHECK(run.Column(run.progress, "mean_return") == std::vector<double>{-3.5});
  CHECK(std::isnan(run.Column(run.evaluation, "collisions")[0]));
  CHECK(run.progress_text == "iteration,mean_return,collisions\n1,-3.5,nan\n");  // kept for the exchange
  CHECK_THROWS_WITH(ParseExperimentRun("runs/on", "iteration,violations\n1,nan\n", "iteration\n", "iteration\n"),
                    Catch::Contains("runs/on/progress.csv:2: column 'violations' is 'nan'"));
}

}  // namespace
}  // namespace safedock::rl
