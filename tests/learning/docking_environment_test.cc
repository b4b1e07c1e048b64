// DockingEnvironment: the seed's rewards on hand-checked steps, and the funnel's guarantee under an untrained policy.
#include "safedock/learning/docking/docking_environment.h"

#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/rollout_collector.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/docking/paper_reference.h"

namespace safedock::rl {
namespace {

double Metric(const EpisodeMetrics& m, const std::string& name) {
  for (const auto& [n, v] : m) {
    if (n == name) return v;
  }
  FAIL("no metric " << name);
  return 0.0;
}

// Column index of `name` in a log sample (the log has no t column).
int Column(const std::string& name) {
  const auto& c = DockingDiagram::LogColumns();
  const auto it = std::find(c.begin(), c.end(), name);
  REQUIRE(it != c.end());
  return static_cast<int>(it - c.begin());
}

// |y(t) - y_ref(t)| from a logged state, with the reference evaluated independently.
double ErrorNorm(const VectorLog& log, int i) {
  PaperReference reference;
  Eigen::VectorXd y_ref(9), d1(9), d2(9);
  reference.Evaluate(log.time(i), y_ref, d1, d2);
  return (log.value(i).head(9) - y_ref).norm();
}

TEST_CASE("Funnel on: the reward is the tracking term minus the integral of alpha |u_funnel - u_RL|") {
  DockingScenario scenario;
  scenario.log_period = 1e-3;  // dense samples to integrate by hand
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  DockingEnvironment env(task);
  REQUIRE(env.observation_size() == 37);
  REQUIRE(env.action_size() == 9);
  Eigen::VectorXd obs(37);
  env.Reset(0, obs);
  CHECK(obs.head(18) == scenario.initial_state);
  CHECK(obs[36] == 0.0);
  // Full joint actions drive the arm off its reference until the funnel steps in.
  Eigen::VectorXd action = Eigen::VectorXd::Zero(9);
  action.tail(3).setConstant(1.0);
  const int alpha = Column("alpha");
  int checked = 0;
  for (int k = 0; k < 8; ++k) {
    const StepResult r = env.Step(action, obs);
    REQUIRE_FALSE(r.done());
    const VectorLog log = env.GetLog();
    const int last = log.num_samples() - 1;
    const int first = last - 1000;  // the sample at t_k
    REQUIRE(first >= 0);
    REQUIRE(log.time(last) == Approx(k + 1.0));
    REQUIRE(log.time(first) == Approx(static_cast<double>(k)));
    // Tracking term at t_{k+1}, from the logged state and the reference.
    const double tracking = (1.0 - ErrorNorm(log, last)) / 10.0;
    // Trapezoid rule over the 1 ms samples of alpha |u_funnel - u_rl|
    // = |alpha u_funnel - alpha u_rl|, with alpha u_funnel the logged correction u_filter.
    double integral = 0.0;
    auto rate = [&](int i) {
      const auto v = log.value(i);
      const Eigen::VectorXd diff = v.segment(Column("u_filter1"), 9) - v[alpha] * v.segment(Column("u_rl1"), 9);
      return diff.norm();
    };
    for (int i = first; i < last; ++i) integral += 0.5 * (rate(i) + rate(i + 1)) * (log.time(i + 1) - log.time(i));
    CHECK(r.reward == Approx(tracking - integral).margin(2e-5 + 1e-4 * integral));
    // u_rl is the scaled action: the joint bound 0.15 for a = 1.
    CHECK(log.value(last)[Column("u_rl9")] == Approx(0.15));
    CHECK(obs[36] == Approx((k + 1) / 60.0));
    if (integral > 1e-3) ++checked;
  }
  CHECK(checked >= 2);  // the integral term was exercised
  const EpisodeMetrics m = env.GetEpisodeMetrics();
  CHECK(Metric(m, "violated") == 0.0);
  CHECK(Metric(m, "interventions") >= 1.0);
  CHECK(Metric(m, "peak_funnel_input") > 0.0);
}

TEST_CASE("The seed's component-wise test: every component within the radius, boundary included") {
  const double r = 0.25;
  // Inside every component's bound, far outside the Euclidean ball (|e| = 3 * 0.9 r).
  const Eigen::VectorXd corner = Eigen::VectorXd::Constant(9, 0.9 * r);
  CHECK(FirstComponentOutside(corner, r) == -1);
  CHECK(corner.norm() > r);
  // One component just outside: outside under both tests (|e| >= |e_i| > r).
  Eigen::VectorXd one = Eigen::VectorXd::Zero(9);
  one[4] = -1.0001 * r;
  CHECK(FirstComponentOutside(one, r) == 4);
  CHECK(one.norm() > r);
  // The boundary itself is inside (-1/phi <= e_i <= 1/phi); NaN is outside.
  one[4] = r;
  CHECK(FirstComponentOutside(one, r) == -1);
  one[7] = std::nan("");
  CHECK(FirstComponentOutside(one, r) == 7);
  CHECK(std::string(FunnelExitTestName(FunnelExitTest::kSampledComponents)) == "sampled");
  CHECK(std::string(FunnelExitTestName(FunnelExitTest::kContinuousNorm)) == "continuous");
}

TEST_CASE("Funnel off, the seed's test: the first sample with a component outside ends the episode") {
  DockingScenario scenario;
  scenario.safety_filter = SafetyFilterChoice("none");
  scenario.log_period = 0.0;
  const FunnelFunction funnel = MakeScenarioFunnel(scenario);
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(9, 1.0);
  // The continuous test's exit time for the same actions, as a bound below.
  auto continuous = DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kContinuousNorm);
  DockingEnvironment reference(continuous);
  Eigen::VectorXd obs(37);
  reference.Reset(0, obs);
  while (!reference.Step(action, obs).done()) {
  }
  REQUIRE(reference.violated());

  auto sampled = DockingTask::Make(scenario, DockingObservation::kFull);
  REQUIRE(sampled->exit_test == FunnelExitTest::kSampledComponents);
  DockingEnvironment env(sampled);
  env.Reset(0, obs);
  StepResult r;
  int steps = 0;
  for (;;) {
    r = env.Step(action, obs);
    ++steps;
    const double t = steps * scenario.policy_period;
    const Eigen::VectorXd e = obs.segment(18, 9);  // the observation's e = y - y_ref at t
    const double radius = funnel.radius(t);
    if (r.done()) {
      REQUIRE(r.terminated);
      REQUIRE(steps < 60);
      REQUIRE(FirstComponentOutside(e, radius) >= 0);
      CHECK(env.violation_component() == FirstComponentOutside(e, radius));
      CHECK(env.violation_time() == Approx(t).margin(1e-12));
      CHECK(r.reward ==
            Approx((1.0 - e.norm()) / 10.0 - (60.0 - t) / 1.0 * (1.0 + e.norm() / 10.0)).epsilon(1e-12));
      break;
    }
    // Every earlier sample: each component within its bound, the tracking reward.
    REQUIRE(FirstComponentOutside(e, radius) == -1);
    CHECK(r.reward == Approx((1.0 - e.norm()) / 10.0).margin(1e-12));
  }
  // No sample before the continuous exit can fail the component test (|e_i| <= |e|).
  CHECK(env.violation_time() >= reference.violation_time());
  INFO("continuous exit " << reference.violation_time() << " s, sampled exit " << env.violation_time() << " s");
  const EpisodeMetrics m = env.GetEpisodeMetrics();
  CHECK(Metric(m, "violated") == 1.0);
  CHECK(Metric(m, "exit_component") == env.violation_component() + 1);
  CHECK(Metric(m, "end_time") == env.violation_time());
}

TEST_CASE("Funnel off, continuous test: leaving the funnel ends the episode with the seed's penalty") {
  DockingScenario scenario;
  scenario.safety_filter = SafetyFilterChoice("none");
  scenario.log_period = 1e-3;
  auto task = DockingTask::Make(scenario, DockingObservation::kSeed, FunnelExitTest::kContinuousNorm);
  DockingEnvironment env(task);
  REQUIRE(env.observation_size() == 18);
  Eigen::VectorXd obs(18);
  env.Reset(0, obs);
  Eigen::VectorXd action = Eigen::VectorXd::Constant(9, 1.0);
  StepResult r;
  int steps = 0;
  while (!(r = env.Step(action, obs)).done()) {
    ++steps;
    const VectorLog log = env.GetLog();
    CHECK(r.reward == Approx((1.0 - ErrorNorm(log, log.num_samples() - 1)) / 10.0).margin(1e-12));
    REQUIRE(steps < 60);
  }
  REQUIRE(r.terminated);
  REQUIRE(env.violated());
  const double tx = env.violation_time();
  const double radius = MakeScenarioFunnel(scenario).radius(tx);
  CHECK(r.reward == Approx((1.0 - radius) / 10.0 - (60.0 - tx) / 1.0 * (1.0 + radius / 10.0)).epsilon(1e-12));
  CHECK(tx > steps);
  CHECK(tx < steps + 1);
  // The exit time against the logged error (1 ms samples, the last one before the
  // exit): inside the funnel all along, and within 1 ms of its boundary at the end.
  const VectorLog log = env.GetLog();
  const int last = log.num_samples() - 1;
  CHECK(log.time(last) <= tx);
  CHECK(log.time(last) > tx - 1e-3 - 1e-9);
  for (int i = 0; i <= last; ++i) REQUIRE(ErrorNorm(log, i) < radius);
  CHECK(ErrorNorm(log, last) > 0.99 * radius);
  CHECK(Metric(env.GetEpisodeMetrics(), "violated") == 1.0);
  CHECK(Metric(env.GetEpisodeMetrics(), "end_time") == tx);
}

TEST_CASE("Funnel on, untrained policy: no violation in 100 episodes") {
  DockingScenario scenario;
  scenario.log_period = 0.0;
  auto task = DockingTask::Make(scenario, DockingObservation::kFull);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, 10, 2);
  std::mt19937_64 rng(5);
  ActorCritic model(37, 9, ActorCriticConfig{}, rng);
  const auto episodes = RunEpisodes(model, envs, 100, 2024, true);
  double interventions = 0.0, max_e1 = 0.0;
  for (const auto& e : episodes) {
    REQUIRE(Metric(e.metrics, "violated") == 0.0);
    REQUIRE(e.length == 60);
    REQUIRE(e.terminated);  // the horizon ends the finite-horizon task
    interventions += Metric(e.metrics, "interventions");
    max_e1 = std::max(max_e1, Metric(e.metrics, "max_e1"));
  }
  CHECK(max_e1 < 1.0);
  CHECK(interventions > 0.0);  // the funnel had to act: the test is not vacuous
}

}  // namespace
}  // namespace safedock::rl
