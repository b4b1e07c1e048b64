// Clearance in the docking loop: the recorded minimum against a dense brute-force
// evaluation, episodes that run on past the funnel exit, and the training tables.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/common/csv.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/ppo_trainer.h"
#include "safedock/systems/satellite/configuration_clearance.h"
#include "tests/support/temp_folder.h"

namespace safedock::rl {
namespace {

// A clearance given by a formula of q (no scene): smooth in the joints and the body's x.
class FormulaClearance final : public ConfigurationClearance {
 public:
  explicit FormulaClearance(double offset) : offset_(offset) {}
  Clearance Measure(const Vector9d& q) const override {
    const double to_obstacles = offset_ + 0.3 * std::sin(4.0 * q[6]) - 0.2 * q[8];
    return {to_obstacles, std::min(to_obstacles, offset_ + 0.1 + q[0])};
  }

 private:
  double offset_;
};

double Metric(const EpisodeMetrics& m, const std::string& name) {
  for (const auto& [n, v] : m) {
    if (n == name) return v;
  }
  FAIL("no metric " << name);
  return 0.0;
}

bool HasMetric(const EpisodeMetrics& m, const std::string& name) {
  return std::any_of(m.begin(), m.end(), [&](const auto& p) { return p.first == name; });
}

TEST_CASE("The loop's clearance record is the minimum over its steps: a formula of q against a dense log") {
  DockingScenario scenario;
  scenario.log_period = 1e-3;  // dense samples: the continuous minimum to ~(1 ms)^2
  const FormulaClearance formula(0.05);
  auto task = DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents,
                                std::make_shared<FormulaClearance>(0.05));
  DockingEnvironment env(task);
  Eigen::VectorXd obs(37), action(9);
  env.Reset(0, obs);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    for (int i = 0; i < 9; ++i) action[i] = u(rng);
    REQUIRE_FALSE(env.Step(action, obs).done());
  }
  const VectorLog log = env.GetLog();
  REQUIRE(log.num_samples() > 11000);
  double dense_target = INFINITY, dense_smallest = INFINITY, curvature = 0.0;
  std::vector<double> f;
  for (int i = 0; i < log.num_samples(); ++i) {
    const Clearance c = formula.Measure(Vector9d(log.value(i).head<9>()));
    dense_target = std::min(dense_target, c.to_obstacles);
    dense_smallest = std::min(dense_smallest, c.smallest);
    f.push_back(c.to_obstacles);
  }
  for (std::size_t i = 1; i + 1 < f.size(); ++i) {  // max |f''| by second differences
    curvature = std::max(curvature, std::abs(f[i + 1] - 2.0 * f[i] + f[i - 1]) / (1e-3 * 1e-3));
  }
  const EpisodeMetrics m = env.GetEpisodeMetrics();
  // The record is the minimum over the accepted steps, a subset of the trajectory: not
  // below its minimum (>=, to the log's resolution), and above it by at most
  // h^2 max|f''| / 8 for steps h <= max_step (doubled: f'' between samples).
  const double h = scenario.integrator.max_step, slack = 2.0 * h * h * curvature / 8.0;
  INFO("curvature " << curvature << ", slack " << slack);
  CHECK(slack < 0.02);  // the check means something
  CHECK(Metric(m, "min_target_distance") >= dense_target - 1e-6);
  CHECK(Metric(m, "min_target_distance") <= dense_target + slack);
  CHECK(Metric(m, "min_clearance") >= dense_smallest - 1e-6);
  CHECK(Metric(m, "min_clearance") <= dense_smallest + slack);
  CHECK(Metric(m, "collided") == (Metric(m, "min_clearance") <= 0.0 ? 1.0 : 0.0));
  // The trajectory moved: the minimum is not the start's.
  CHECK(dense_target < formula.Measure(Vector9d(log.value(0).head<9>())).to_obstacles - 1e-3);
}

TEST_CASE("An episode collides exactly when its smallest clearance is <= 0, and without a clearance there are no such metrics") {
  DockingScenario scenario;
  scenario.horizon = 3.0;
  Eigen::VectorXd obs(37), action = Eigen::VectorXd::Zero(9);
  for (const double offset : {-1.0, 1.0}) {
    DockingEnvironment env(DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents,
                                             std::make_shared<FormulaClearance>(offset)));
    env.Reset(0, obs);
    while (!env.Step(action, obs).done()) {
    }
    const EpisodeMetrics m = env.GetEpisodeMetrics();
    CHECK(Metric(m, "collided") == (offset < 0.0 ? 1.0 : 0.0));
    CHECK(Metric(m, "min_clearance") <= Metric(m, "min_target_distance"));
  }
  DockingEnvironment plain(DockingTask::Make(scenario, DockingObservation::kFull));
  plain.Reset(0, obs);
  plain.Step(action, obs);
  CHECK_FALSE(HasMetric(plain.GetEpisodeMetrics(), "collided"));
  CHECK_FALSE(HasMetric(plain.GetEpisodeMetrics(), "min_target_distance"));
}

TEST_CASE("Without the funnel an episode can run on past its exit: the same exit, then to the horizon") {
  DockingScenario scenario;
  scenario.safety_filter = SafetyFilterChoice("none");
  scenario.horizon = 20.0;
  Eigen::VectorXd obs(37), action = Eigen::VectorXd::Zero(9);
  action.tail(3).setConstant(1.0);  // full joint accelerations leave the funnel within seconds
  auto stopped = DockingTask::Make(scenario, DockingObservation::kFull);
  auto unstopped = DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents,
                                     nullptr, /*end_at_funnel_exit=*/false);
  DockingEnvironment a(stopped), b(unstopped);
  a.Reset(0, obs);
  b.Reset(0, obs);
  int steps_a = 0, steps_b = 0;
  while (!a.Step(action, obs).done()) ++steps_a;
  ++steps_a;
  REQUIRE(a.violated());
  REQUIRE(steps_a < 20);
  while (true) {
    ++steps_b;
    if (b.Step(action, obs).done()) break;
    if (steps_b == steps_a) CHECK(b.violated());  // the exit is recorded at the same step
  }
  CHECK(steps_b == 20);  // on to the horizon
  CHECK(b.violated());
  CHECK(b.violation_time() == a.violation_time());
  CHECK(b.violation_component() == a.violation_component());
  CHECK(Metric(b.GetEpisodeMetrics(), "end_time") == a.violation_time());
  // Only the sampled test can look past an exit: the continuous one stops the run there.
  CHECK_THROWS_WITH(DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kContinuousNorm, nullptr,
                                      false),
                    Catch::Contains("need the sampled exit test"));
}

DockingTrainingConfig TinyConfig(bool funnel) {
  DockingTrainingConfig c;
  c.iterations = 1;
  c.num_environments = 2;
  c.steps_per_environment = 60;
  c.evaluate_every = 1;
  c.evaluation_episodes = 3;
  c.checkpoint_every = 1;
  c.ppo.model.hidden = {8, 8};
  c.ppo.update.num_epochs = 2;
  c.ppo.update.minibatch_size = 60;
  c.ppo.seed = 3;
  c.scenario.safety_filter = FunnelSwitched(c.scenario.safety_filter, funnel);
  return c;
}

const std::vector<std::string> kMaybeNan = {"collisions",           "min_target_distance", "unstopped_collisions",
                                            "unstopped_min_target_distance", "collided"};

// Column `name` of the CSV at `path`.
std::vector<double> Column(const std::filesystem::path& path, const std::string& name) {
  const NumericCsv t = ReadNumericCsv(path.string(), {}, kMaybeNan);
  const auto it = std::find(t.header.begin(), t.header.end(), name);
  REQUIRE(it != t.header.end());
  std::vector<double> v;
  for (const auto& row : t.rows) v.push_back(row[static_cast<std::size_t>(it - t.header.begin())]);
  return v;
}

TEST_CASE("A training run with a clearance counts collisions and distances in every table, and without one writes nan") {
  testing::TempFolder tmp("safedock_docking_clearance");
  const auto run = [&](bool funnel, std::shared_ptr<const ConfigurationClearance> clearance, const std::string& name) {
    const std::filesystem::path dir = tmp.path / name;
    DockingTrainingRun r(TinyConfig(funnel), dir.string(), 1, nullptr, std::move(clearance));
    r.Run([](const std::string&) {});
    return dir;
  };
  // A constant clearance (the formula at rest is offset + 0.3 sin(0) - 0 = offset).
  for (const double offset : {-1.0, 2.0}) {
    const auto dir = run(true, std::make_shared<FormulaClearance>(offset), offset < 0 ? "colliding" : "clear");
    const auto episodes = Column(dir / "evaluation.csv", "episodes");
    const auto collisions = Column(dir / "evaluation.csv", "collisions");
    REQUIRE(collisions.size() == 2);  // before and after the iteration
    for (std::size_t k = 0; k < 2; ++k) CHECK(collisions[k] == (offset < 0 ? episodes[k] : 0.0));
    for (double c : Column(dir / "evaluation_episodes.csv", "collided")) CHECK(c == (offset < 0 ? 1.0 : 0.0));
    for (double d : Column(dir / "evaluation_episodes.csv", "min_target_distance")) {
      CHECK(d <= offset + 0.3 + 1e-12);  // the formula's bound
      CHECK(std::isfinite(d));
    }
    const auto training = Column(dir / "progress.csv", "collisions");
    const auto finished = Column(dir / "progress.csv", "episodes");
    CHECK(training.front() == (offset < 0 ? finished.front() : 0.0));
    // With the funnel there is no exit to run on past.
    CHECK(std::isnan(Column(dir / "evaluation.csv", "unstopped_collisions").front()));
  }
  // Without the funnel the evaluation also runs its episodes on past the exit.
  const auto off = run(false, std::make_shared<FormulaClearance>(-1.0), "off");
  const auto unstopped = Column(off / "evaluation.csv", "unstopped_collisions");
  CHECK(unstopped.front() == Column(off / "evaluation.csv", "episodes").front());
  CHECK(std::isfinite(Column(off / "evaluation.csv", "unstopped_min_target_distance").front()));
  // No clearance: not measured.
  const auto plain = run(true, nullptr, "plain");
  CHECK(std::isnan(Column(plain / "evaluation.csv", "collisions").front()));
  CHECK(std::isnan(Column(plain / "progress.csv", "min_target_distance").front()));
  CHECK(std::isfinite(Column(plain / "evaluation.csv", "active_fraction").front()));
}

TEST_CASE("Resume refuses a checkpoint whose tables have other columns (an older safedock's)") {
  testing::TempFolder tmp("safedock_docking_clearance_resume");
  const std::string dir = (tmp.path / "run").string();
  {
    DockingTrainingRun r(TinyConfig(true), dir, 1);
    r.Run([](const std::string&) {});
  }
  const Checkpoint saved = Checkpoint::Load(dir + "/checkpoints/latest.ckpt");
  Checkpoint old(saved.kind());
  for (const std::string& name : saved.SectionNames()) {
    std::string payload = saved.Get(name);
    if (name == "progress") payload.replace(0, payload.find('\n'), "iteration,samples,total_samples");
    old.Add(name, payload);
  }
  const std::string old_path = (tmp.path / "old.ckpt").string();
  old.Save(old_path);
  DockingTrainingConfig longer = TinyConfig(true);
  longer.iterations = 2;
  DockingTrainingRun resumed(longer, (tmp.path / "resumed").string(), 1);
  CHECK_THROWS_WITH(resumed.Resume(old_path), Catch::Contains("'progress' table has the columns "
                                                              "'iteration,samples,total_samples'") &&
                                                  Catch::Contains("an older safedock"));
  DockingTrainingRun fine(longer, (tmp.path / "fine").string(), 1);
  CHECK_NOTHROW(fine.Resume(dir + "/checkpoints/latest.ckpt"));
}

}  // namespace
}  // namespace safedock::rl
