// DiagramEnvironment, VectorEnvironment and the rollout collector, on Pendulum-v1.
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/nn/dense.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/rollout_collector.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"

namespace safedock::rl {
namespace {

// Gymnasium's Pendulum-v1 step, written out independently of GymPendulum.
struct GymStep {
  double theta, theta_dot;
  double Step(double u) {
    u = std::clamp(u, -2.0, 2.0);
    const double th = std::remainder(theta, 2.0 * std::numbers::pi);
    const double cost = th * th + 0.1 * theta_dot * theta_dot + 0.001 * u * u;
    theta_dot = std::clamp(theta_dot + (3.0 * 10.0 / 2.0 * std::sin(theta) + 3.0 * u) * 0.05, -8.0, 8.0);
    theta += theta_dot * 0.05;
    return -cost;
  }
};

TEST_CASE("PendulumEnvironment reproduces Gymnasium's episode step by step") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  PendulumEnvironment env(diagram);
  REQUIRE(env.observation_size() == 3);
  REQUIRE(env.action_size() == 1);
  Eigen::VectorXd obs(3);
  env.Reset(42, obs);
  // The reset draw, by hand: theta = pi (2 U - 1), theta_dot = 2 U - 1.
  std::mt19937_64 rng(42);
  GymStep ref{std::numbers::pi * (2.0 * nn::UniformUnit(rng) - 1.0), 2.0 * nn::UniformUnit(rng) - 1.0};
  CHECK(obs[0] == Approx(std::cos(ref.theta)).epsilon(1e-15));
  CHECK(obs[1] == Approx(std::sin(ref.theta)).epsilon(1e-15));
  CHECK(obs[2] == ref.theta_dot);
  std::mt19937_64 actions(7);
  double total = 0.0;
  for (int k = 0; k < PendulumEnvironment::kEpisodeSteps; ++k) {
    const double a = 3.0 * nn::UniformUnit(actions) - 1.5;  // some outside [-1, 1]: clipped
    const StepResult r = env.Step(Eigen::VectorXd::Constant(1, a), obs);
    const double expected = ref.Step(2.0 * std::clamp(a, -1.0, 1.0));
    REQUIRE(r.reward == Approx(expected).margin(1e-12));
    REQUIRE(obs[2] == Approx(ref.theta_dot).margin(1e-12));
    REQUIRE(obs[1] == Approx(std::sin(ref.theta)).margin(1e-12));
    total += r.reward;
    CHECK_FALSE(r.terminated);
    CHECK(r.truncated == (k + 1 == PendulumEnvironment::kEpisodeSteps));
  }
  CHECK(env.episode_return() == Approx(total).epsilon(1e-14));
  CHECK(env.time() == Approx(10.0).epsilon(1e-12));
  CHECK_THROWS_AS(env.Step(Eigen::VectorXd::Zero(1), obs), std::logic_error);
  CHECK_THROWS_AS(env.Step(Eigen::VectorXd::Constant(1, std::nan("")), obs), std::logic_error);
  env.Reset(1, obs);
  CHECK_THROWS_AS(env.Step(Eigen::VectorXd::Constant(1, std::nan("")), obs), std::invalid_argument);
}

TEST_CASE("DiagramEnvironment adds the running reward's increment and checks its ports") {
  // x' = u: reward = x (after the step), running reward = -x, so r = x(t+1) - (x(t+1) - x(t)) = x(t).
  DiagramBuilder b("integrator_task");
  auto* integrator = b.AddSystem<Integrator>(1, "x");
  auto* negate = b.AddSystem<Gain>(-1.0, 1, "minus_x");
  b.Connect(integrator->get_output_port(0), negate->get_input_port(0));
  b.ExportInput(integrator->get_input_port(0), "action");
  b.ExportOutput(integrator->get_output_port(0), "observation");
  b.ExportOutput(integrator->get_output_port(0), "reward");
  b.ExportOutput(negate->get_output_port(0), "running_reward");
  std::shared_ptr<const Diagram> diagram(b.Build());
  DiagramEnvironmentConfig config;
  config.running_reward_port = "running_reward";
  config.step_period = 0.5;
  config.horizon = 2.0;
  config.action_lower = Eigen::VectorXd::Constant(1, -4.0);
  config.action_upper = Eigen::VectorXd::Constant(1, 4.0);
  config.integrator.integrator = IntegratorScheme::kRk4;
  config.integrator.fixed_step = 0.01;
  DiagramEnvironment env(diagram, config);
  Eigen::VectorXd obs(1);
  env.Reset(0, obs);
  CHECK(obs[0] == 0.0);
  double x = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double a = 0.25 * (k + 1);  // u = 4 a... scaled: -4 + (a + 1) / 2 * 8 = 4 a
    const StepResult r = env.Step(Eigen::VectorXd::Constant(1, a), obs);
    CHECK(r.reward == Approx(x).margin(1e-12));
    x += 4.0 * a * 0.5;
    CHECK(obs[0] == Approx(x).epsilon(1e-12));
    CHECK(r.truncated == (k == 3));
  }
  DiagramEnvironmentConfig bad = config;
  bad.reward_port = "nope";
  CHECK_THROWS_WITH(DiagramEnvironment(diagram, bad), Catch::Contains("reward port 'nope'"));
  bad = config;
  bad.horizon = 1.7;
  CHECK_THROWS_WITH(DiagramEnvironment(diagram, bad), Catch::Contains("whole number of step periods"));
  bad = config;
  bad.action_upper[0] = -5.0;
  CHECK_THROWS_WITH(DiagramEnvironment(diagram, bad), Catch::Contains("lower < upper"));
}

ActorCritic SmallModel() {
  std::mt19937_64 rng(3);
  return ActorCritic(3, 1, ActorCriticConfig{.hidden = {16, 16}}, rng);
}

TEST_CASE("Rollouts are identical for any thread count and follow their seeds") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<PendulumEnvironment>(diagram); };
  Rollout reference;
  for (int threads : {1, 2, 3}) {
    VectorEnvironment envs(factory, 5, threads);
    VectorRolloutCollector collector(envs, 230, 11);  // one episode of 200 steps, then a cut one
    ActorCritic model = SmallModel();
    Rollout r;
    collector.Collect(model, 4, &r);
    REQUIRE(r.size() == 5 * 230);
    REQUIRE(r.episodes.size() == 5);
    if (threads == 1) {
      reference = r;
      continue;
    }
    CHECK(r.batch.observations == reference.batch.observations);
    CHECK(r.batch.actions == reference.batch.actions);
    CHECK(r.batch.old_logp == reference.batch.old_logp);
    for (std::size_t j = 0; j < r.transitions.size(); ++j) {
      REQUIRE(r.transitions[j].reward == reference.transitions[j].reward);
      REQUIRE(r.transitions[j].next_value == reference.transitions[j].next_value);
    }
  }
  // Structure: environment i's samples are contiguous; step 200 truncates (bootstrap
  // from the final observation), the last step is a cut.
  for (int i = 0; i < 5; ++i) {
    const Transition& end = reference.transitions[static_cast<std::size_t>(i * 230 + 199)];
    CHECK(end.truncated);
    CHECK_FALSE(end.terminated);
    CHECK(end.next_value != 0.0);
    CHECK(reference.transitions[static_cast<std::size_t>(i * 230 + 229)].truncated);
    CHECK_FALSE(reference.transitions[static_cast<std::size_t>(i * 230 + 100)].truncated);
  }
  // The episode return equals a replay of the recorded actions in a fresh environment.
  PendulumEnvironment replay(diagram);
  Eigen::VectorXd obs(3);
  replay.Reset(reference.episodes[2].seed, obs);
  double ret = 0.0;
  for (int t = 0; t < 200; ++t) ret += replay.Step(reference.batch.actions.col(2 * 230 + t), obs).reward;
  CHECK(ret == reference.episodes[2].episode_return);
  CHECK(reference.episodes[2].length == 200);
}

TEST_CASE("RunEpisodes: identical for any thread count, the same episodes for any number of environments") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<PendulumEnvironment>(diagram); };
  VectorEnvironment one(factory, 1, 1);
  VectorEnvironment four(factory, 4, 1);
  VectorEnvironment four_threaded(factory, 4, 3);
  ActorCritic model = SmallModel();
  const auto a = RunEpisodes(model, one, 6, 99, true);
  const auto b = RunEpisodes(model, four, 6, 99, true);
  const auto c = RunEpisodes(model, four_threaded, 6, 99, true);
  REQUIRE(a.size() == 6);
  for (std::size_t e = 0; e < 6; ++e) {
    CHECK(b[e].episode_return == c[e].episode_return);  // bit for bit
    // And for another batch width: the policy acts through Mlp::Infer, whose
    // columns do not depend on the batch.
    CHECK(a[e].episode_return == b[e].episode_return);
    CHECK(a[e].seed == b[e].seed);
  }
  CHECK(a[0].episode_return != a[1].episode_return);
}

TEST_CASE("A failing environment's error reaches the caller") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<PendulumEnvironment>(diagram); };
  VectorEnvironment envs(factory, 3, 2);
  Eigen::MatrixXd obs;
  envs.ResetAll({1, 2, 3}, &obs);
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(1, 3);
  actions(0, 1) = std::nan("");
  std::vector<StepResult> results;
  CHECK_THROWS_WITH(envs.Step(actions, {1, 1, 1}, &obs, &results), Catch::Contains("action entry 0 is NaN"));
  CHECK_THROWS_AS(VectorEnvironment(factory, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace safedock::rl
