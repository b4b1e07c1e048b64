#include "safedock/learning/docking/docking_training_config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>
#include <stdexcept>
#include <vector>

#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/internal/config_schema_yaml.h"
#include "safedock/common/internal/yaml_reader.h"

namespace safedock::rl {

DockingTrainingConfig::DockingTrainingConfig() {
  scenario.log_period = 0.0;  // training needs no trajectory log
}

namespace {

using config::Bind;
using config::BindChoice;
using config::FieldRange;
using config::FieldTable;
using config::kInfinity;
using Limits = DockingTrainingLimits;
using Fail = std::function<void(const std::string&, const std::string&)>;

// The task: which scenario, what the policy sees, how an exit is detected.
void AddTaskFields(FieldTable<DockingTrainingConfig>& t) {
  t.push_back(Bind<DockingTrainingConfig>(
      {.key = "scenario",
       .doc = "docking scenario YAML file, relative to this file (\"\": the paper's built-in scenario, "
              "`safedock config` prints its format; log_period is set to 0 for training)"},
      &DockingTrainingConfig::scenario_file));
  t.push_back(BindChoice<DockingTrainingConfig>(
      {.key = "observation",
       .doc = "what the policy sees: full (state, e, e_dot, t/T: 37; ours) or seed (the plant state: 18, the paper's)"},
      &DockingTrainingConfig::observation,
      std::vector<std::pair<std::string, DockingObservation>>{{"full", DockingObservation::kFull},
                                                              {"seed", DockingObservation::kSeed}}));
  t.push_back(BindChoice<DockingTrainingConfig>(
      {.key = "violation_test",
       .doc =
           "funnel off: sampled (the paper's: some |e_i| > 1/phi at a sample) or continuous (|e| = 1/phi, any time)"},
      &DockingTrainingConfig::exit_test,
      std::vector<std::pair<std::string, FunnelExitTest>>{{"sampled", FunnelExitTest::kSampledComponents},
                                                          {"continuous", FunnelExitTest::kContinuousNorm}}));
}

// The run's layout and bookkeeping.
void AddRunFields(FieldTable<DockingTrainingConfig>& t) {
  using C = DockingTrainingConfig;
  t.push_back(Bind<C>({.key = "iterations", .range = FieldRange().AtLeast(1).AtMost(Limits::kMaxIterations),
                       .doc = "PPO iterations of the run (the paper's figures run to about 500)"},
                      &C::iterations));
  t.push_back(Bind<C>({.key = "num_environments", .range = FieldRange().AtLeast(1).AtMost(Limits::kMaxEnvironments),
                       .doc = "environments stepped together, one rollout each per iteration (67 x 60 = 4020 "
                              "samples: RLlib's train batch of 4000 rounded up to whole 60-step episodes)"},
                      &C::num_environments));
  t.push_back(Bind<C>({.key = "steps_per_environment",
                       .range = FieldRange().AtLeast(1).AtMost(static_cast<double>(Limits::kMaxSamplesPerIteration)),
                       .units = "steps", .doc = "steps of each environment per iteration"},
                      &C::steps_per_environment));
  t.push_back(Bind<C>({.key = "evaluate_every", .range = FieldRange().AtLeast(0), .units = "iterations",
                       .doc = "between evaluations (0: only before and after training; ours)"},
                      &C::evaluate_every));
  t.push_back(Bind<C>({.key = "evaluation_episodes",
                       .range = FieldRange().AtLeast(1).AtMost(Limits::kMaxEvaluationEpisodes),
                       .doc = "episodes per evaluation (ours: the evaluations the figures plot)"},
                      &C::evaluation_episodes));
  t.push_back(Bind<C>({.key = "checkpoint_every", .range = FieldRange().AtLeast(1), .units = "iterations",
                       .doc = "between kept checkpoints; the last is always written (ours)"},
                      &C::checkpoint_every));
  t.push_back(Bind<C>({.key = "seed", .doc = "RNG seed of the networks, rollouts, shuffling and evaluations (ours)"},
                      [](auto& c) -> auto& { return c.ppo.seed; }));
}

// PPO's model: discounting and the networks.
void AddModelFields(FieldTable<DockingTrainingConfig>& t) {
  using C = DockingTrainingConfig;
  t.push_back(Bind<C>({.key = "gamma", .range = FieldRange().AtLeast(0).AtMost(1), .doc = "discount (the paper's)"},
                      [](auto& c) -> auto& { return c.ppo.gamma; }));
  t.push_back(Bind<C>({.key = "lambda", .range = FieldRange().AtLeast(0).AtMost(1), .doc = "GAE lambda (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.lambda; }));
  t.push_back(Bind<C>(
      {.key = "hidden",
       .range = FieldRange().AtLeast(1).AtMost(Limits::kMaxHiddenWidth).Count(1, Limits::kMaxHiddenLayers),
       .units = "neurons",
       .doc = "hidden layer widths of each network, policy and value apart (RLlib's fcnet_hiddens)",
       .items = "layer widths"},
      [](auto& c) -> auto& { return c.ppo.model.hidden; }));
  t.push_back(BindChoice<C>({.key = "activation", .doc = "hidden activation (RLlib's fcnet_activation)"},
                            [](auto& c) -> auto& { return c.ppo.model.activation; },
                            std::vector<std::pair<std::string, nn::Activation>>{{"tanh", nn::Activation::kTanh},
                                                                                {"relu", nn::Activation::kRelu}}));
  t.push_back(Bind<C>({.key = "normalize_observations",
                       .doc = "running mean/std filter of the observations (RLlib's MeanStdFilter; off: its NoFilter)"},
                      [](auto& c) -> auto& { return c.ppo.model.normalize_observations; }));
}

// PPO's update: SGD, Adam, the loss's coefficients.
void AddUpdateFields(FieldTable<DockingTrainingConfig>& t) {
  using C = DockingTrainingConfig;
  const FieldRange finite = FieldRange().AtLeast(0).Below(kInfinity);
  t.push_back(Bind<C>({.key = "num_epochs", .range = FieldRange().AtLeast(1).AtMost(Limits::kMaxEpochs),
                       .doc = "SGD passes over each batch (RLlib's num_sgd_iter)"},
                      [](auto& c) -> auto& { return c.ppo.update.num_epochs; }));
  t.push_back(Bind<C>({.key = "minibatch_size",
                       .range = FieldRange().AtLeast(1).AtMost(static_cast<double>(Limits::kMaxSamplesPerIteration)),
                       .units = "samples", .doc = "samples per SGD step (the paper's \"batch size 128\")"},
                      [](auto& c) -> auto& { return c.ppo.update.minibatch_size; }));
  t.push_back(Bind<C>({.key = "learning_rate", .range = finite, .doc = "Adam's, both networks (the paper's)"},
                      [](auto& c) -> auto& { return c.ppo.update.learning_rate; }));
  t.push_back(Bind<C>({.key = "max_grad_norm", .range = finite,
                       .doc = "global-norm gradient clip per network, 0: off (RLlib's grad_clip: None)"},
                      [](auto& c) -> auto& { return c.ppo.update.max_grad_norm; }));
  t.push_back(Bind<C>({.key = "kl_target", .range = FieldRange().Above(0).Below(kInfinity),
                       .doc = "target of the adaptive KL coefficient (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.update.kl_target; }));
  t.push_back(Bind<C>({.key = "kl_coeff", .range = finite,
                       .doc = "initial KL coefficient, adapted x1.5 / x0.5 after every update (the paper's)"},
                      [](auto& c) -> auto& { return c.ppo.update.loss.kl_coeff; }));
  t.push_back(Bind<C>(
      {.key = "clip_param", .range = finite, .doc = "eps of the ratio clip [1 - eps, 1 + eps] (RLlib's)"},
      [](auto& c) -> auto& { return c.ppo.update.loss.clip_param; }));
  t.push_back(Bind<C>({.key = "vf_clip_param", .range = FieldRange().Above(0),
                       .doc = "cap on the squared value error (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.update.loss.vf_clip_param; }));
  t.push_back(Bind<C>({.key = "vf_loss_coeff", .range = finite, .doc = "weight of the value loss (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.update.loss.vf_loss_coeff; }));
  t.push_back(Bind<C>({.key = "entropy_coeff", .range = finite, .doc = "weight of the entropy bonus (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.update.loss.entropy_coeff; }));
  t.push_back(Bind<C>({.key = "standardize_advantages",
                       .doc = "advantages -> (A - mean) / max(std, 1e-8) over the batch (RLlib's)"},
                      [](auto& c) -> auto& { return c.ppo.update.standardize_advantages; }));
}

FieldTable<DockingTrainingConfig> MakeFields() {
  FieldTable<DockingTrainingConfig> table;
  AddTaskFields(table);
  AddRunFields(table);
  AddModelFields(table);
  AddUpdateFields(table);
  return table;
}

// The checks across fields, after each field's own: products of sizes and the networks'
// parameters (in 64 bits, before anything is allocated), the logged samples of an
// evaluation, the horizon in whole policy periods. `fail(key, message)` throws.
void CheckAcrossFields(const DockingTrainingConfig& c, const Fail& fail) {
  const std::int64_t batch = std::int64_t{c.num_environments} * c.steps_per_environment;
  if (batch > Limits::kMaxSamplesPerIteration) {
    fail("steps_per_environment", "num_environments x steps_per_environment = " + std::to_string(c.num_environments) +
                                      " x " + std::to_string(c.steps_per_environment) + " = " + std::to_string(batch) +
                                      " samples per iteration is out of range, expected at most " +
                                      std::to_string(Limits::kMaxSamplesPerIteration));
  }
  std::int64_t parameters = 0, in = Limits::kObservationBound;
  for (const int h : c.ppo.model.hidden) {
    parameters += (in + 1) * h;
    in = h;
  }
  parameters += (in + 1) * Limits::kActionBound;
  if (parameters > Limits::kMaxNetworkParameters) {
    fail("hidden", "hidden gives networks of " + std::to_string(parameters) + " parameters (counted with " +
                       std::to_string(Limits::kObservationBound) + " inputs), expected at most " +
                       std::to_string(Limits::kMaxNetworkParameters));
  }
  const double log_period = c.scenario.log_period > 0.0 ? c.scenario.log_period : 0.1;
  const double samples = c.evaluation_episodes * (c.scenario.horizon / log_period);
  if (!(samples <= Limits::kMaxEvaluationSamples)) {
    fail("evaluation_episodes",
         "evaluation_episodes x horizon / log period = " + std::to_string(c.evaluation_episodes) + " x " +
             FormatYamlDouble(c.scenario.horizon) + " s / " + FormatYamlDouble(log_period) +
             " s = " + FormatForMessage(samples) + " logged samples per evaluation, expected at most " +
             FormatForMessage(Limits::kMaxEvaluationSamples));
  }
  const double steps = c.scenario.horizon / c.scenario.policy_period;
  if (!(std::abs(steps - std::round(steps)) <= 1e-9 * steps)) {
    fail("scenario", "scenario = (horizon " + FormatYamlDouble(c.scenario.horizon) + " s, policy period " +
                         FormatYamlDouble(c.scenario.policy_period) +
                         " s) is out of range, expected a horizon of whole policy periods");
  }
}

}  // namespace

const config::FieldTable<DockingTrainingConfig>& DockingTrainingConfigFields() {
  static const FieldTable<DockingTrainingConfig> table = MakeFields();
  return table;
}

std::string DockingTrainingConfigSettingsTable() { return config::FieldsMarkdownTable(DockingTrainingConfigFields()); }

void ValidateDockingTrainingConfig(const DockingTrainingConfig& config) {
  ValidateDockingScenario(config.scenario);
  const Fail fail = [](const std::string&, const std::string& message) {
    throw std::invalid_argument("training config: " + message);
  };
  config::ValidateFields(DockingTrainingConfigFields(), config, fail);
  CheckAcrossFields(config, fail);
}

DockingTrainingConfig ParseDockingTrainingConfig(const std::string& yaml, const std::string& source,
                                                 const std::string& base_dir) {
  internal::YamlDocument document(source, "the training config");
  internal::YamlMapReader root = document.Root(yaml);
  internal::FieldReader reader(&root);
  DockingTrainingConfig c;
  internal::ReadFields(reader, DockingTrainingConfigFields(), &c);
  reader.RefuseUnknownKeys();
  if (!c.scenario_file.empty()) {
    std::filesystem::path path(c.scenario_file);
    if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
    RequireRegularFile(path.string(), "scenario file");  // LoadDockingScenario refuses directories only
    c.scenario = LoadDockingScenario(path.string());
    c.scenario_file = path.string();
  }
  CheckAcrossFields(c,
                    [&document](const std::string& key, const std::string& message) { document.Fail({key}, message); });
  return c;
}

DockingTrainingConfig LoadDockingTrainingConfig(const std::string& path) {
  RequireRegularFile(path, "training config");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot read the training config");
  std::stringstream text;
  text << in.rdbuf();
  return ParseDockingTrainingConfig(text.str(), path, std::filesystem::path(path).parent_path().string());
}

std::string DockingTrainingConfigToYaml(const DockingTrainingConfig& c) {
  return config::FieldsToYaml(DockingTrainingConfigFields(), c,
                              {"safedock training config (safedock train --config FILE); every key is optional"});
}

}  // namespace safedock::rl
