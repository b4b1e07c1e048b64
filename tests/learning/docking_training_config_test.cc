// The docking training config file: defaults, round trip, and errors that name the
// file, line, key and value (duplicate keys included).
#include "safedock/learning/docking/docking_training_config.h"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

namespace safedock::rl {
namespace {

using Catch::Contains;

DockingTrainingConfig Parse(const std::string& yaml) { return ParseDockingTrainingConfig(yaml, "t.yaml", ""); }

std::string Error(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("Training config: keys left out keep the seed's defaults; a written config reads back") {
  const DockingTrainingConfig defaults;
  const DockingTrainingConfig empty = Parse("");
  CHECK(empty.iterations == defaults.iterations);
  CHECK(empty.ppo.update.learning_rate == defaults.ppo.update.learning_rate);

  DockingTrainingConfig c = Parse(
      "iterations: 3\nseed: 18446744073709551615\ngamma: 0.95\nhidden: [8, 16]\nactivation: relu\n"
      "observation: seed\nviolation_test: continuous\nnormalize_observations: false\nlearning_rate: 3e-4\n");
  CHECK(c.iterations == 3);
  CHECK(c.ppo.seed == UINT64_MAX);
  CHECK(c.ppo.gamma == 0.95);
  CHECK(c.ppo.model.hidden == std::vector<int>{8, 16});
  CHECK(c.ppo.model.activation == nn::Activation::kRelu);
  CHECK(c.observation == DockingObservation::kSeed);
  CHECK(c.exit_test == FunnelExitTest::kContinuousNorm);
  CHECK_FALSE(c.ppo.model.normalize_observations);
  CHECK(c.ppo.update.learning_rate == 3e-4);

  c.ppo.update.kl_target = 1.0 / 3.0;
  const DockingTrainingConfig back = Parse(DockingTrainingConfigToYaml(c));
  CHECK(back.ppo.update.kl_target == c.ppo.update.kl_target);
  CHECK(back.ppo.seed == c.ppo.seed);
  CHECK(back.ppo.model.hidden == c.ppo.model.hidden);
  CHECK(back.exit_test == c.exit_test);
}

TEST_CASE("Training config: wrong values name the line, key and value") {
  CHECK(Error("iterations: 2\ngamma: 1.5\n") == "t.yaml:2: gamma = 1.5 is out of range, expected 0 <= gamma <= 1");
  CHECK_THAT(Error("iterations: 2\nlearnin_rate: 0.1\n"), Contains("t.yaml:2: unknown key 'learnin_rate'"));
  CHECK(Error("iterations: two\n") == "t.yaml:1: iterations = 'two' is not an integer");
  CHECK(Error("seed: -1\n") == "t.yaml:1: seed = '-1' is not an integer >= 0");
  CHECK(Error("hidden: [8, x]\n") == "t.yaml:1: hidden[1] = 'x' is not an integer");
  CHECK(Error("hidden: 8\n") == "t.yaml:1: hidden is a scalar ('8'), expected a list of layer widths, e.g. [256, 256]");
  CHECK_THAT(Error("observation: all\n"), Contains("t.yaml:1: observation = 'all' is not a valid observation") &&
                                              Contains("expected full"));
  CHECK(Error("activation: sigmoid\n") ==
        "t.yaml:1: activation = 'sigmoid' is not a valid activation, expected tanh or relu");
  CHECK(Error("standardize_advantages: perhaps\n") ==
        "t.yaml:1: standardize_advantages = 'perhaps' is not a boolean, expected true or false");
}

TEST_CASE("Training config: a key given twice is refused (it used to take the last)") {
  CHECK(Error("learning_rate: 0.001\niterations: 2\nlearning_rate: 0.1\n") ==
        "t.yaml:3: duplicate key 'learning_rate' (first given at line 1)");
  CHECK(Error("seed: 1\nseed: 1\n") == "t.yaml:2: duplicate key 'seed' (first given at line 1)");
}

}  // namespace
}  // namespace safedock::rl
