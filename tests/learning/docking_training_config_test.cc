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

TEST_CASE("Training config: keys left out keep the seed's defaults, and a written config reads back") {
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

TEST_CASE("Training config: sizes beyond the limits are refused with the key, line and value before allocating") {
  // A million layer widths: refused from the list's length, not after reading them.
  std::string huge = "hidden: [";
  for (int i = 0; i < 1000000; ++i) huge += i ? ", 8" : "8";
  CHECK(Error(huge + "]\n") == "t.yaml:1: hidden has 1000000 layer widths, expected 1 to 16");
  CHECK(Error("hidden: []\n") == "t.yaml:1: hidden has 0 layer widths, expected 1 to 16");
  CHECK(Error("iterations: 2\nhidden: [8, 0]\n") == "t.yaml:2: hidden = 0 is out of range, expected 1 <= hidden <= 4096");
  CHECK(Error("hidden: [100000, 100000]\n") ==
        "t.yaml:1: hidden = 100000 is out of range, expected 1 <= hidden <= 4096");
  CHECK(Error("hidden: [4096, 4096, 4096]\n") ==
        "t.yaml:1: hidden gives networks of 33902610 parameters (counted with 64 inputs), expected at most 20000000");
  CHECK(Parse("hidden: [4096, 4096]\n").ppo.model.hidden.size() == 2);  // 17 M parameters: allowed
  // Products that overflowed int: 100000 x 100000 environments x steps.
  CHECK(Error("num_environments: 10000\nsteps_per_environment: 100000\n") ==
        "t.yaml:2: num_environments x steps_per_environment = 10000 x 100000 = 1000000000 samples per iteration is "
        "out of range, expected at most 1000000");
  CHECK(Error("num_environments: 100000\n") ==
        "t.yaml:1: num_environments = 100000 is out of range, expected 1 <= num_environments <= 10000");
  CHECK(Error("steps_per_environment: 2000000000\n") ==
        "t.yaml:1: steps_per_environment = 2000000000 is out of range, expected 1 <= steps_per_environment <= 1000000");
  CHECK(Error("iterations: 0\n") == "t.yaml:1: iterations = 0 is out of range, expected 1 <= iterations <= 10000000");
  CHECK(Error("num_epochs: 2000000000\n") ==
        "t.yaml:1: num_epochs = 2000000000 is out of range, expected 1 <= num_epochs <= 10000");
  CHECK(Error("evaluation_episodes: 100000\n") ==
        "t.yaml:1: evaluation_episodes x horizon / log period = 100000 x 60.0 s / 0.1 s = 6e+07 logged samples per "
        "evaluation, expected at most 5e+07");
}

}  // namespace
}  // namespace safedock::rl
