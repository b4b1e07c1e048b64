// DockingEpisodeDriver: RunDockingEpisode and DockingEnvironment step through it, so
// they end an episode the same way, exits included that once surfaced as exceptions
// (a FunnelViolation escaping a fixed-step method; the integrator giving up at the
// funnel law's singular boundary). Other failures stay errors.
#include "safedock/diagrams/docking/docking_episode_driver.h"

#include <catch2/catch.hpp>
#include <memory>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/systems/docking/action_sequence_policy.h"

namespace safedock {
namespace {

DockingLoopOptions FullObservation() {
  DockingLoopOptions options;
  options.observation = DockingObservation::kFull;
  return options;
}

// One episode of normalised action a = +-1 (every input at a bound) held throughout,
// run both ways; the results must agree bit for bit.
struct BothWays {
  DockingEpisodeResult loop;
  double env_return = 0.0;
  bool env_violated = false;
  double env_violation_time = 0.0;
  int env_steps = 0;
};

BothWays RunBothWays(const DockingScenario& scenario, double sign) {
  const int steps = static_cast<int>(scenario.horizon / scenario.policy_period);
  const Eigen::Matrix<double, 9, 1> action = sign > 0 ? scenario.action_upper : scenario.action_lower;
  Eigen::MatrixXd actions = action.replicate(1, steps);
  DockingLoopOptions options;
  options.observation = DockingObservation::kFull;
  options.exit_test = FunnelExitTest::kSampledComponents;
  const DockingDiagram loop = MakeDockingDiagram(
      scenario, std::make_shared<ActionSequencePolicy>(actions, scenario.policy_period, scenario.horizon), options);
  BothWays out;
  out.loop = RunDockingEpisode(loop, 0);
  rl::DockingEnvironment env(rl::DockingTask::Make(scenario, DockingObservation::kFull));
  Eigen::VectorXd obs(env.observation_size());
  env.Reset(0, obs);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(9, sign);
  while (!env.done()) env.Step(a, obs);
  out.env_return = env.episode_return();
  out.env_violated = env.violated();
  out.env_violation_time = env.violation_time();
  out.env_steps = env.steps();
  return out;
}

void CheckSame(const BothWays& b) {
  CHECK(b.env_violated == b.loop.violated);
  CHECK(b.env_return == b.loop.episode_return);
  CHECK(b.env_steps == b.loop.policy_steps);
  if (b.loop.violated) CHECK(b.env_violation_time == b.loop.violation_time);
}

TEST_CASE("Driven to the singular boundary by saturated actuators, both runners end at the same exit, as a value") {
  DockingScenario s;
  s.log_period = 0.0;
  s.input_limit = 1.0;  // the funnel controller gets no more authority than the learner's bound
  s.horizon = 20.0;
  int singular = 0;
  for (const double sign : {1.0, -1.0}) {
    const BothWays b = RunBothWays(s, sign);
    INFO("sign " << sign << ": " << b.loop.violation_message);
    REQUIRE(b.loop.violated);  // a full push at the bound leaves the funnel
    CheckSame(b);
    CHECK(std::max(b.loop.max_e1_norm, b.loop.max_e2_norm) >= 0.999);
    singular += b.loop.violation_singular;
  }
  CHECK(singular >= 1);  // the case that was an IntegrationFailure in DockingEnvironment
}

TEST_CASE("A FunnelViolation escaping a fixed-step method is the exit for both runners, not an exception") {
  DockingScenario s;
  s.log_period = 0.0;
  s.input_limit = 0.5;  // half the learner's bound: the full push wins within seconds
  s.horizon = 20.0;
  s.safety_filter = SafetyFilterChoice("funnel");
  s.integrator.integrator = IntegratorScheme::kRk4;
  s.integrator.fixed_step = 0.05;  // a step that crosses the boundary: the controller is evaluated outside
  int boundary = 0;
  for (const double sign : {1.0, -1.0}) {
    const BothWays b = RunBothWays(s, sign);
    INFO("sign " << sign << ": " << b.loop.violation_message);
    REQUIRE(b.loop.violated);
    CheckSame(b);
    boundary += b.loop.violation_message.find("left the funnel at t =") != std::string::npos;
    CHECK_FALSE(b.loop.violation_singular);
  }
  CHECK(boundary >= 1);  // the controller evaluated past the boundary: an exception before the driver
}

TEST_CASE("Failures away from the funnel's boundary stay errors, with their type") {
  DockingScenario s;
  s.log_period = 0.0;
  s.horizon = 5.0;
  s.integrator.rtol = 1e-14;
  s.integrator.atol = 1e-16;
  s.integrator.min_step = 0.01;  // the tolerances need far shorter steps: the method gives up at once
  s.integrator.max_step = 0.05;
  const DockingDiagram loop = MakeDockingDiagram(
      s, std::make_shared<ActionSequencePolicy>(Eigen::MatrixXd::Zero(9, 5), 1.0, 5.0),
      FullObservation());
  CHECK_THROWS_AS(RunDockingEpisode(loop, 0), IntegrationFailure);
  rl::DockingEnvironment env(rl::DockingTask::Make(s, DockingObservation::kFull));
  Eigen::VectorXd obs(env.observation_size());
  env.Reset(0, obs);
  CHECK_THROWS_AS(env.Step(Eigen::VectorXd::Zero(9), obs), IntegrationFailure);
}

TEST_CASE("The driver's periods end at t_k + period, the last exactly at the horizon") {
  DockingScenario s;
  s.log_period = 0.0;
  s.policy_period = 0.1;
  s.horizon = 60.0;
  const DockingDiagram loop =
      MakeDockingDiagram(s, std::make_shared<ActionSequencePolicy>(Eigen::MatrixXd::Zero(9, 1), 0.1, 60.0),
                         FullObservation());
  const DockingEpisodeDriver driver(loop);
  CHECK(driver.num_steps() == 600);
  CHECK(driver.PeriodEnd(0) == 0.1);
  CHECK(driver.PeriodEnd(9) == 0.1 + 9 * 0.1);
  CHECK(driver.PeriodEnd(599) == 60.0);  // 0.1 + 599 * 0.1 is an ulp off
  CHECK(0.1 + 599 * 0.1 != 60.0);
}

}  // namespace
}  // namespace safedock
