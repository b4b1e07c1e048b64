// The docking training config file: defaults, round trip, and errors that name the
// file, line, key and value (duplicate keys included); its field table against
// hand-written truths (members, ranges), old written configs (as checkpoints embed
// them) and the settings table of docs/learning.md.
#include "safedock/learning/docking/docking_training_config.h"
#include "tests/support/doc_section.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <numbers>
#include <string>
#include <unistd.h>

#include "safedock/learning/rl/checkpoint.h"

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
  CHECK(Error("iterations: 2\nhidden: [8, 0]\n") ==
        "t.yaml:2: hidden = 0 is out of range, expected 1 <= hidden <= 4096");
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

TEST_CASE("Training config: every key sets its own member (checked member by member)") {
  const DockingTrainingConfig c = Parse(
      "observation: seed\nviolation_test: continuous\niterations: 7\nnum_environments: 3\nsteps_per_environment: 20\n"
      "evaluate_every: 2\nevaluation_episodes: 5\ncheckpoint_every: 4\nseed: 9\ngamma: 0.5\nlambda: 0.25\n"
      "hidden: [3, 4, 5]\nactivation: relu\nnormalize_observations: true\nnum_epochs: 6\nminibatch_size: 11\n"
      "learning_rate: 0.125\nmax_grad_norm: 2.5\nkl_target: 0.0625\nkl_coeff: 0.375\nclip_param: 0.1875\n"
      "vf_clip_param: 12.5\nvf_loss_coeff: 0.75\nentropy_coeff: 0.03125\nstandardize_advantages: false\n");
  CHECK(c.scenario_file.empty());
  CHECK(c.observation == DockingObservation::kSeed);
  CHECK(c.exit_test == FunnelExitTest::kContinuousNorm);
  CHECK(c.iterations == 7);
  CHECK(c.num_environments == 3);
  CHECK(c.steps_per_environment == 20);
  CHECK(c.evaluate_every == 2);
  CHECK(c.evaluation_episodes == 5);
  CHECK(c.checkpoint_every == 4);
  CHECK(c.ppo.seed == 9);
  CHECK(c.ppo.gamma == 0.5);
  CHECK(c.ppo.lambda == 0.25);
  CHECK(c.ppo.model.hidden == std::vector<int>{3, 4, 5});
  CHECK(c.ppo.model.activation == nn::Activation::kRelu);
  CHECK(c.ppo.model.normalize_observations);
  CHECK(c.ppo.update.num_epochs == 6);
  CHECK(c.ppo.update.minibatch_size == 11);
  CHECK(c.ppo.update.learning_rate == 0.125);
  CHECK(c.ppo.update.max_grad_norm == 2.5);
  CHECK(c.ppo.update.kl_target == 0.0625);
  CHECK(c.ppo.update.loss.kl_coeff == 0.375);
  CHECK(c.ppo.update.loss.clip_param == 0.1875);
  CHECK(c.ppo.update.loss.vf_clip_param == 12.5);
  CHECK(c.ppo.update.loss.vf_loss_coeff == 0.75);
  CHECK(c.ppo.update.loss.entropy_coeff == 0.03125);
  CHECK_FALSE(c.ppo.update.standardize_advantages);
  CHECK(config::Specs(DockingTrainingConfigFields()).size() == 26);  // the 25 keys above and `scenario`
}

// A value of `spec`'s kind other than `value`, inside the range (and the checks across fields).
config::FieldValue Another(const config::FieldSpec& spec, const config::FieldValue& value) {
  using config::FieldKind;
  switch (spec.kind) {
    case FieldKind::kDouble: return std::get<double>(value) / 3.0 + 1.0 / 7.0;
    case FieldKind::kInt: return std::get<std::int64_t>(value) + 1;
    case FieldKind::kUint64: return std::uint64_t{18446744073709551557u};
    case FieldKind::kBool: return !std::get<bool>(value);
    case FieldKind::kChoice: return spec.range.names.at(spec.range.names.at(0) == std::get<std::string>(value) ? 1 : 0);
    case FieldKind::kIntList: return std::vector<std::int64_t>{7, 5, 3};
    default: FAIL("no other value for " << spec.key);
  }
  return value;
}

// A fresh folder under the temporary directory.
std::filesystem::path TemporaryFolder() {
  const auto dir = std::filesystem::temp_directory_path() / ("safedock_config_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST_CASE("Training config: every field changed from its default reads back identically from the written YAML") {
  const std::filesystem::path dir = TemporaryFolder();
  DockingScenario scenario;
  scenario.horizon = 30.0;
  std::ofstream(dir / "s.yaml") << DockingScenarioToYaml(scenario);
  DockingTrainingConfig c;
  const config::FieldTable<DockingTrainingConfig>& fields = DockingTrainingConfigFields();
  for (const auto& f : fields) {
    if (f.spec.key == "scenario") f.set(c, (dir / "s.yaml").string());
    else f.set(c, Another(f.spec, f.get(c)));
  }
  REQUIRE_NOTHROW(ValidateDockingTrainingConfig(c));
  const std::string yaml = DockingTrainingConfigToYaml(c);
  const DockingTrainingConfig back = Parse(yaml);
  const DockingTrainingConfig defaults;
  for (const auto& f : fields) {
    INFO(f.spec.key);
    CHECK(f.get(back) == f.get(c));
    CHECK(f.get(back) != f.get(defaults));
  }
  CHECK(back.scenario.horizon == 30.0);
  CHECK(DockingTrainingConfigToYaml(back) == yaml);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Training config: a path that is not plain YAML is written quoted and reads back") {
  const std::filesystem::path dir = TemporaryFolder();
  const std::filesystem::path file = dir / "my scenario: #1 \\\"x\\\".yaml";
  std::ofstream(file) << DockingScenarioToYaml(DockingScenario());
  DockingTrainingConfig c;
  c.scenario_file = file.string();
  const std::string yaml = DockingTrainingConfigToYaml(c);
  CHECK_THAT(yaml, Contains("scenario: \"" + dir.string() + "/my scenario: #1 \\\\\\\"x\\\\\\\".yaml\""));
  CHECK(Parse(yaml).scenario_file == file.string());
  std::filesystem::remove_all(dir);
}

// One field's range, written out by hand: values just outside it at each end (as YAML
// text and as the message prints them) and the range as the message states it.
struct RangeCase {
  const char* key;
  const char* below;
  const char* below_printed;
  const char* above;  // "" if unbounded above
  const char* above_printed;
  const char* range;
};

constexpr RangeCase kRanges[] = {
    {"iterations", "0", "0", "10000001", "10000001", "1 <= iterations <= 10000000"},
    {"num_environments", "0", "0", "10001", "10001", "1 <= num_environments <= 10000"},
    {"steps_per_environment", "0", "0", "1000001", "1000001", "1 <= steps_per_environment <= 1000000"},
    {"evaluate_every", "-1", "-1", "", "", "evaluate_every >= 0"},
    {"evaluation_episodes", "0", "0", "100001", "100001", "1 <= evaluation_episodes <= 100000"},
    {"checkpoint_every", "0", "0", "", "", "checkpoint_every >= 1"},
    {"gamma", "-0.5", "-0.5", "1.5", "1.5", "0 <= gamma <= 1"},
    {"lambda", "-1e-300", "-1.0e-300", "1.0000000000000002", "1.0000000000000002", "0 <= lambda <= 1"},
    {"hidden", "[8, 0]", "0", "[4097]", "4097", "1 <= hidden <= 4096"},
    {"num_epochs", "0", "0", "10001", "10001", "1 <= num_epochs <= 10000"},
    {"minibatch_size", "0", "0", "1000001", "1000001", "1 <= minibatch_size <= 1000000"},
    {"learning_rate", "-0.5", "-0.5", ".inf", ".inf", "0 <= learning_rate < inf"},
    {"max_grad_norm", "-1", "-1.0", ".inf", ".inf", "0 <= max_grad_norm < inf"},
    {"kl_target", "0", "0.0", ".inf", ".inf", "0 < kl_target < inf"},
    {"kl_coeff", "-0.5", "-0.5", ".nan", ".nan", "0 <= kl_coeff < inf"},
    {"clip_param", "-0.5", "-0.5", ".inf", ".inf", "0 <= clip_param < inf"},
    {"vf_clip_param", "0", "0.0", "", "", "vf_clip_param > 0"},
    {"vf_loss_coeff", "-0.5", "-0.5", ".inf", ".inf", "0 <= vf_loss_coeff < inf"},
    {"entropy_coeff", "-0.5", "-0.5", ".inf", ".inf", "0 <= entropy_coeff < inf"},
};

TEST_CASE("Training config: each field's range is refused at both ends with its key, line, value and range") {
  for (const RangeCase& r : kRanges) {
    INFO(r.key);
    CHECK(Error(std::string("seed: 1\n") + r.key + ": " + r.below + "\n") ==
          std::string("t.yaml:2: ") + r.key + " = " + r.below_printed + " is out of range, expected " + r.range);
    if (*r.above != '\0') {
      CHECK(Error(std::string("seed: 1\n\n") + r.key + ": " + r.above + "\n") ==
            std::string("t.yaml:3: ") + r.key + " = " + r.above_printed + " is out of range, expected " + r.range);
    }
    const config::Field<DockingTrainingConfig>* field = config::FindField(DockingTrainingConfigFields(), r.key);
    REQUIRE(field != nullptr);
    CHECK(config::DescribeRange(field->spec) == (std::string(r.key) == "hidden" ? "1 to 16 layer widths, each " : "") +
                                                    std::string(r.range));
  }
  // Every field with a range is in the list above (the others: a free seed, names, booleans, a path).
  int ranged = 0;
  for (const auto& f : DockingTrainingConfigFields()) ranged += f.spec.range.lower || f.spec.range.upper ? 1 : 0;
  CHECK(ranged == static_cast<int>(std::size(kRanges)));
  CHECK(Error("hidden: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17]\n") ==
        "t.yaml:1: hidden has 17 layer widths, expected 1 to 16");
  CHECK(Error("observation: seed\nviolation_test: both\n") ==
        "t.yaml:2: violation_test = 'both' is not a valid violation test, expected sampled or continuous");
  CHECK(Error("iterations: 3000000000\n") == "t.yaml:1: iterations = '3000000000' is beyond the range of an int");
}

TEST_CASE("Training config: an in-memory config is validated with the reader's messages, without a line") {
  auto error = [](const DockingTrainingConfig& c) {
    try {
      ValidateDockingTrainingConfig(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DockingTrainingConfig c;
  CHECK(error(c).empty());
  c.ppo.gamma = 1.5;
  CHECK(error(c) == "training config: gamma = 1.5 is out of range, expected 0 <= gamma <= 1");
  c = DockingTrainingConfig();
  c.ppo.model.hidden.clear();
  CHECK(error(c) == "training config: hidden has 0 layer widths, expected 1 to 16");
  c = DockingTrainingConfig();
  c.ppo.update.kl_target = std::numeric_limits<double>::quiet_NaN();
  CHECK(error(c) == "training config: kl_target = .nan is out of range, expected 0 < kl_target < inf");
  c = DockingTrainingConfig();
  c.num_environments = 10000;
  c.steps_per_environment = 1000;
  CHECK(error(c) == "training config: num_environments x steps_per_environment = 10000 x 1000 = 10000000 samples per "
                    "iteration is out of range, expected at most 1000000");
}

TEST_CASE("Training config: an unknown key is refused with its line and the keys of the format") {
  CHECK(Error("iterations: 2\nlearnin_rate: 0.1\n") ==
        "t.yaml:2: unknown key 'learnin_rate'; expected one of scenario, observation, violation_test, iterations, "
        "num_environments, steps_per_environment, evaluate_every, evaluation_episodes, checkpoint_every, seed, gamma, "
        "lambda, hidden, activation, normalize_observations, num_epochs, minibatch_size, learning_rate, max_grad_norm, "
        "kl_target, kl_coeff, clip_param, vf_clip_param, vf_loss_coeff, entropy_coeff, standardize_advantages");
  CHECK(Error("gamma: {a: 1}\n") == "t.yaml:1: gamma is a map, expected a number");
}

TEST_CASE("Training config: configs written by earlier versions (as checkpoints embed them) still read") {
  const Checkpoint full =
      Checkpoint::Load(std::string(SAFEDOCK_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/tiny_training.ckpt");
  const DockingTrainingConfig a = Parse(full.Get("config"));
  CHECK(a.observation == DockingObservation::kFull);
  CHECK(a.ppo.model.hidden == std::vector<int>{2});
  CHECK(a.ppo.model.activation == nn::Activation::kTanh);
  CHECK(a.steps_per_environment == 60);
  CHECK(a.ppo.update.minibatch_size == 30);
  CHECK(a.evaluate_every == 0);
  const Checkpoint seed =
      Checkpoint::Load(std::string(SAFEDOCK_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/tiny_seed_observation.ckpt");
  const DockingTrainingConfig b = Parse(seed.Get("config"));
  CHECK(b.observation == DockingObservation::kSeed);
  CHECK(b.ppo.model.activation == nn::Activation::kRelu);
  CHECK(b.ppo.model.normalize_observations);
  CHECK(b.steps_per_environment == 30);
  // Written anew, each reads back to the same config.
  for (const DockingTrainingConfig* c : {&a, &b}) {
    const DockingTrainingConfig back = Parse(DockingTrainingConfigToYaml(*c));
    CHECK(config::Values(DockingTrainingConfigFields(), back) == config::Values(DockingTrainingConfigFields(), *c));
  }
}

TEST_CASE("Training config: the scenarios that committed checkpoints embed (the old format) read as the paper's") {
  // Both were trained on the paper's scenario, logging nothing (funnel.enabled: true,
  // a cbf map beside dwell_time_funnel: the format before the filter registry).
  DockingScenario paper;
  paper.log_period = 0.0;
  for (const char* name : {"tiny_training.ckpt", "tiny_seed_observation.ckpt"}) {
    INFO(name);
    const Checkpoint c = Checkpoint::Load(std::string(SAFEDOCK_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/" + name);
    const DockingScenario s = ParseDockingScenario(c.Get("scenario"), name);
    CHECK(config::Values(DockingScenarioFields(), s) == config::Values(DockingScenarioFields(), paper));
    CHECK(s.safety_filter.kind == "dwell_time_funnel");
    CHECK(s.safety_filter.settings.empty());
    CHECK(s.funnel.phi == 8.0 / std::numbers::pi);
  }
}

TEST_CASE("Training config: the settings table of docs/learning.md is the field table's rendering, byte for byte") {
  const std::string table = DockingTrainingConfigSettingsTable();
  INFO("docs/learning.md's table should read (between the two markers):\n" << table);
  CHECK(test::DocSection("docs/learning.md", "<!-- training config settings: generated by DockingTrainingConfigSettingsTable() -->\n", "<!-- end of the training config settings -->") == table);
}

}  // namespace
}  // namespace safedock::rl
