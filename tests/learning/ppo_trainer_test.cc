// PpoTrainer: Pendulum-v1 learns; checkpoints restore the learner exactly.
#include "safedock/learning/rl/ppo_trainer.h"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/pendulum/pendulum_training.h"
#include "safedock/learning/rl/checkpoint.h"

namespace safedock::rl {
namespace {

PpoTrainerConfig PendulumConfig() { return ZooPendulumConfig(1); }

double MeanReturn(const std::vector<EpisodeRecord>& episodes) {
  double s = 0.0;
  for (const auto& e : episodes) s += e.episode_return;
  return s / static_cast<double>(episodes.size());
}

TEST_CASE("PPO learns to swing up and balance Pendulum-v1") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<PendulumEnvironment>(diagram); };
  VectorEnvironment envs(factory, 4, 2);
  VectorRolloutCollector collector(envs, 1024, 5);
  PpoTrainer trainer(PendulumConfig(), 3, 1);
  VectorEnvironment eval_envs(factory, 10, 2);
  const double before = MeanReturn(RunEpisodes(trainer.model(), eval_envs, 20, 77, false));
  // Budget: 24 iterations of 4096 steps = 98,304 steps (the zoo's 100k).
  for (int k = 0; k < 24; ++k) trainer.RunIteration(collector);
  const double after = MeanReturn(RunEpisodes(trainer.model(), eval_envs, 20, 77, false));
  INFO("mean return of 20 greedy episodes: before " << before << ", after " << after);
  CHECK(before < -900.0);
  CHECK(after > -600.0);
}

// A small learner on Pendulum: 2 environments x 256 steps.
struct SmallRun {
  std::shared_ptr<const Diagram> diagram = PendulumEnvironment::MakeDiagram();
  VectorEnvironment envs{[this](int) { return std::make_unique<PendulumEnvironment>(diagram); }, 2, 1};
  VectorRolloutCollector collector{envs, 256, 9};
  static PpoTrainerConfig Config() {
    PpoTrainerConfig c = PendulumConfig();
    c.model.hidden = {8, 8};
    c.model.normalize_observations = true;
    c.update.num_epochs = 2;
    c.update.minibatch_size = 64;
    c.update.loss.kl_coeff = 0.2;
    return c;
  }
};

void RequireSameLearner(PpoTrainer& a, PpoTrainer& b) {
  Eigen::VectorXf pa, pb;
  a.model().policy().GetParameters(&pa);
  b.model().policy().GetParameters(&pb);
  REQUIRE(pa == pb);
  a.model().value().GetParameters(&pa);
  b.model().value().GetParameters(&pb);
  REQUIRE(pa == pb);
  REQUIRE(a.model().normalizer().mean() == b.model().normalizer().mean());
  REQUIRE(a.updater().kl_coeff() == b.updater().kl_coeff());
  REQUIRE(a.updater().policy_adam().first_moment() == b.updater().policy_adam().first_moment());
  REQUIRE(a.iteration() == b.iteration());
  REQUIRE(a.total_samples() == b.total_samples());
}

TEST_CASE("A restored checkpoint continues the run bit for bit") {
  SmallRun run;
  PpoTrainer straight(SmallRun::Config(), 3, 1);
  for (int k = 0; k < 2; ++k) straight.RunIteration(run.collector);
  Checkpoint checkpoint("ppo-test");
  straight.AddToCheckpoint(&checkpoint);
  const std::string bytes = checkpoint.Serialize();
  const IterationStats third = straight.RunIteration(run.collector);

  PpoTrainer resumed(SmallRun::Config(), 3, 1);
  resumed.RestoreFromCheckpoint(Checkpoint::Parse(bytes, "memory"));
  CHECK(resumed.iteration() == 2);
  const IterationStats again = resumed.RunIteration(run.collector);
  CHECK(again.mean_return == third.mean_return);
  CHECK(again.update.final_kl == third.update.final_kl);
  RequireSameLearner(straight, resumed);
  // The KL coefficient moved (and was restored): RLlib's adaptation ran.
  CHECK(straight.updater().kl_coeff() != 0.2);
}

TEST_CASE("A checkpoint of another learner is refused with the reason") {
  SmallRun run;
  PpoTrainer trainer(SmallRun::Config(), 3, 1);
  trainer.RunIteration(run.collector);
  Checkpoint checkpoint("ppo-test");
  trainer.AddToCheckpoint(&checkpoint);
  PpoTrainerConfig wider = SmallRun::Config();
  wider.model.hidden = {16, 8};
  PpoTrainer other(wider, 3, 1);
  CHECK_THROWS_WITH(other.RestoreFromCheckpoint(checkpoint), Catch::Contains("section 'model'") &&
                                                                  Catch::Contains("do not match"));
  PpoTrainerConfig unnormalized = SmallRun::Config();
  unnormalized.model.normalize_observations = false;
  PpoTrainer third(unnormalized, 3, 1);
  CHECK_THROWS_WITH(third.RestoreFromCheckpoint(checkpoint), Catch::Contains("normalisation"));
  // A damaged section is named.
  Checkpoint damaged("ppo-test");
  damaged.Add("learner", checkpoint.Get("learner"));
  damaged.Add("model", checkpoint.Get("model").substr(0, 200));
  damaged.Add("policy_adam", checkpoint.Get("policy_adam"));
  damaged.Add("value_adam", checkpoint.Get("value_adam"));
  PpoTrainer fourth(SmallRun::Config(), 3, 1);
  CHECK_THROWS_WITH(fourth.RestoreFromCheckpoint(damaged), Catch::Contains("section 'model'") &&
                                                                Catch::Contains("truncated"));
  // Nothing was changed by the refused restores.
  CHECK(fourth.iteration() == 0);
}

}  // namespace
}  // namespace safedock::rl
