// A trained policy runs as a block: evaluation through the learning environment and
// simulation through the docking diagram give the same trajectory, return and exit
// for a seed, with each safety filter and exit test.
#include "safedock/learning/docking/learned_policy.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {
namespace {

// A policy network with weights large enough to act (the orthogonal head gain 0.01
// would give actions near 0): every parameter drawn from N(0, scale^2).
std::shared_ptr<ActorCritic> RandomModel(int observation_size, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto model = std::make_shared<ActorCritic>(observation_size, 9, ActorCriticConfig{{32, 32}}, rng);
  ActorCritic::Network::Vector p;
  model->policy().GetParameters(&p);
  std::normal_distribution<float> normal(0.0f, static_cast<float>(scale));
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] = normal(rng);
  model->policy().SetParameters(p);
  return model;
}

struct EnvironmentEpisode {
  EpisodeRecord record;
  VectorLog log;
};

EnvironmentEpisode RunInEnvironment(const DockingScenario& scenario, DockingObservation observation,
                                    FunnelExitTest exit_test, ActorCritic model, bool explore) {
  auto task = DockingTask::Make(scenario, observation, exit_test);
  VectorEnvironment envs([&](int) { return std::make_unique<DockingEnvironment>(task); }, 1, 1);
  EnvironmentEpisode out;
  const auto records = RunEpisodes(model, envs, 1, 7, explore, [&](int, const Environment& env) {
    out.log = static_cast<const DockingEnvironment&>(env).GetLog();
  });
  out.record = records.at(0);
  return out;
}

void CheckSameEpisode(const DockingScenario& scenario, DockingObservation observation, FunnelExitTest exit_test,
                      double scale, bool expect_exit, bool explore = false) {
  const int d_obs = DockingDiagram::ObservationSize(observation);
  const auto model = RandomModel(d_obs, scale, 11);
  const EnvironmentEpisode env = RunInEnvironment(scenario, observation, exit_test, *model, explore);
  auto policy = std::make_shared<LearnedPolicy>(model, scenario.action_lower, scenario.action_upper, !explore);
  const DockingDiagram docking = MakeDockingDiagram(scenario, policy, DockingLoopOptions{observation, exit_test, nullptr, nullptr});
  // Exploring, the policy block's generator draws what RunEpisodes' episode 0 draws.
  const DockingEpisodeResult diagram = RunDockingEpisode(docking, TrainedDockingPolicy::EpisodeSeed(7, 0));
  INFO("filter " << docking.filter_name() << ", exit test " << FunnelExitTestName(exit_test));
  CHECK(diagram.violated == expect_exit);
  double env_violated = -1.0, env_end = -1.0;
  for (const auto& [name, value] : env.record.metrics) {
    if (name == "violated") env_violated = value;
    if (name == "end_time") env_end = value;
  }
  CHECK(env_violated == (diagram.violated ? 1.0 : 0.0));
  CHECK(env_end == diagram.end_time);
  CHECK(env.record.length == diagram.policy_steps);
  CHECK(env.record.episode_return == diagram.episode_return);
  REQUIRE(env.log.num_samples() == diagram.log.num_samples());
  REQUIRE(env.log.num_samples() > 3);
  // Bit for bit. At a sampling instant t_k the log's inputs differ by design: the
  // diagram logs after its events (the new action a_k, right limit), the environment
  // before the learner's next step (a_{k-1}, left limit); the state, the reference
  // and the errors are the same there too.
  const int inputs = 18, reference = 27, filter_columns = 38;  // alpha onwards may depend on u_rl
  for (int i = 0; i < env.log.num_samples(); ++i) {
    INFO("sample " << i << " at t = " << env.log.time(i));
    REQUIRE(env.log.time(i) == diagram.log.time(i));
    const double k = env.log.time(i) / scenario.policy_period;
    const auto a = env.log.value(i), b = diagram.log.value(i);
    if (k == std::round(k)) {
      REQUIRE(a.head(inputs) == b.head(inputs));
      REQUIRE(a.segment(reference, filter_columns - reference) == b.segment(reference, filter_columns - reference));
    } else {
      REQUIRE(a == b);
    }
  }
}

TEST_CASE("LearnedPolicy: the environment and the diagram give the same episode, funnel on", "[learned_policy]") {
  DockingScenario scenario;
  scenario.log_period = 0.5;
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents, 0.5, false);
  CheckSameEpisode(scenario, DockingObservation::kSeed, FunnelExitTest::kSampledComponents, 0.5, false);
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents, 0.5, false, true);
}

TEST_CASE("LearnedPolicy: the same episode without the funnel, to the exit, for both exit tests", "[learned_policy]") {
  DockingScenario scenario;
  scenario.log_period = 0.5;
  scenario.safety_filter = SafetyFilterChoice("none");
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents, 1.0, true);
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kContinuousNorm, 1.0, true);
}

TEST_CASE("LearnedPolicy: the same episode under the CBF filter and the funnel always on", "[learned_policy]") {
  DockingScenario scenario;
  scenario.log_period = 0.5;
  scenario.safety_filter = SafetyFilterChoice("cbf");
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kContinuousNorm, 1.0, false);
  scenario.safety_filter = SafetyFilterChoice("funnel");
  CheckSameEpisode(scenario, DockingObservation::kFull, FunnelExitTest::kSampledComponents, 1.0, false);
}

TEST_CASE("LearnedPolicy: deterministic acts are the clipped, scaled mean, and bad input is refused", "[learned_policy]") {
  const auto model = RandomModel(18, 0.5, 5);
  const DockingScenario s;
  LearnedPolicy policy(model, s.action_lower, s.action_upper);
  Eigen::VectorXd obs = Eigen::VectorXd::LinSpaced(18, -1.0, 1.0), action(9);
  std::mt19937_64 rng(1);
  policy.Act(obs, rng, action);
  // Independently: the network's mean through Distribution (the training path).
  ActorCritic copy = *model;
  Eigen::MatrixXd input, mean, log_std;
  copy.Preprocess(obs, &input);
  copy.Distribution(input, &mean, &log_std);
  for (int i = 0; i < 9; ++i) {
    const double c = std::clamp(mean(i, 0), -1.0, 1.0);
    CHECK(action[i] == s.action_lower[i] + 0.5 * (c + 1.0) * (s.action_upper[i] - s.action_lower[i]));
  }
  Eigen::VectorXd wrong(17);
  CHECK_THROWS_WITH(policy.Act(wrong, rng, action), Catch::Contains("LearnedPolicy::Act"));
  CHECK_THROWS_WITH(LearnedPolicy(model, s.action_lower.head(3), s.action_upper), Catch::Contains("sizes 3 and 9"));
  CHECK_THROWS_WITH(LearnedPolicy(nullptr, s.action_lower, s.action_upper), Catch::Contains("null"));
}

}  // namespace
}  // namespace safedock::rl
