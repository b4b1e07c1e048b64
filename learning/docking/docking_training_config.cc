#include "safedock/learning/docking/docking_training_config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/internal/yaml_reader.h"

namespace safedock::rl {

DockingTrainingConfig::DockingTrainingConfig() {
  scenario.log_period = 0.0;  // training needs no trajectory log
}

namespace {

using Fail = std::function<void(const char*, const std::string&)>;
using Limits = DockingTrainingLimits;

// "1 <= value <= upper" for integer `key`.
void RequireCount(std::int64_t value, const char* key, std::int64_t upper, const Fail& fail) {
  if (value < 1 || value > upper) {
    fail(key, std::string(key) + " = " + std::to_string(value) + " is out of range, expected 1 <= " + key +
                  " <= " + std::to_string(upper));
  }
}

// The sizes: counts, their products, the networks (computed in 64 bits, before anything is allocated).
void CheckSizes(const DockingTrainingConfig& c, const Fail& fail) {
  RequireCount(c.iterations, "iterations", Limits::kMaxIterations, fail);
  RequireCount(c.num_environments, "num_environments", Limits::kMaxEnvironments, fail);
  RequireCount(c.steps_per_environment, "steps_per_environment", Limits::kMaxSamplesPerIteration, fail);
  const std::int64_t batch = std::int64_t{c.num_environments} * c.steps_per_environment;
  if (batch > Limits::kMaxSamplesPerIteration) {
    fail("steps_per_environment", "num_environments x steps_per_environment = " + std::to_string(c.num_environments) +
                                      " x " + std::to_string(c.steps_per_environment) + " = " + std::to_string(batch) +
                                      " samples per iteration is out of range, expected at most " +
                                      std::to_string(Limits::kMaxSamplesPerIteration));
  }
  RequireCount(c.evaluation_episodes, "evaluation_episodes", Limits::kMaxEvaluationEpisodes, fail);
  RequireCount(c.ppo.update.num_epochs, "num_epochs", Limits::kMaxEpochs, fail);
  RequireCount(c.ppo.update.minibatch_size, "minibatch_size", Limits::kMaxSamplesPerIteration, fail);
  const std::vector<int>& hidden = c.ppo.model.hidden;
  if (hidden.empty() || hidden.size() > static_cast<std::size_t>(Limits::kMaxHiddenLayers)) {
    fail("hidden", "hidden has " + std::to_string(hidden.size()) + " layer widths, expected 1 to " +
                       std::to_string(Limits::kMaxHiddenLayers));
  }
  std::int64_t parameters = 0, in = Limits::kObservationBound;
  for (int h : hidden) {
    RequireCount(h, "hidden", Limits::kMaxHiddenWidth, fail);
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
    fail("evaluation_episodes", "evaluation_episodes x horizon / log period = " + std::to_string(c.evaluation_episodes) +
                                    " x " + FormatYamlDouble(c.scenario.horizon) + " s / " +
                                    FormatYamlDouble(log_period) + " s = " + FormatForMessage(samples) +
                                    " logged samples per evaluation, expected at most " +
                                    FormatForMessage(Limits::kMaxEvaluationSamples));
  }
}

// The checks; `fail(key, message)` throws, naming the key's line if it can.
void Check(const DockingTrainingConfig& c, const Fail& fail) {
  auto require = [&](bool ok, const char* key, const std::string& value, const char* expected) {
    if (!ok) fail(key, std::string(key) + " = " + value + " is out of range, expected " + expected);
  };
  const PpoTrainerConfig& p = c.ppo;
  CheckSizes(c, fail);
  require(c.evaluate_every >= 0, "evaluate_every", std::to_string(c.evaluate_every), ">= 0");
  require(c.checkpoint_every >= 1, "checkpoint_every", std::to_string(c.checkpoint_every), ">= 1");
  require(p.gamma >= 0.0 && p.gamma <= 1.0, "gamma", FormatYamlDouble(p.gamma), "0 <= gamma <= 1");
  require(p.lambda >= 0.0 && p.lambda <= 1.0, "lambda", FormatYamlDouble(p.lambda), "0 <= lambda <= 1");
  require(p.update.learning_rate >= 0.0 && std::isfinite(p.update.learning_rate), "learning_rate",
          FormatYamlDouble(p.update.learning_rate), "0 <= learning_rate < inf");
  require(p.update.max_grad_norm >= 0.0 && std::isfinite(p.update.max_grad_norm), "max_grad_norm",
          FormatYamlDouble(p.update.max_grad_norm), "0 <= max_grad_norm < inf (0: off)");
  require(p.update.kl_target > 0.0 && std::isfinite(p.update.kl_target), "kl_target", FormatYamlDouble(p.update.kl_target),
          "0 < kl_target < inf");
  require(p.update.loss.kl_coeff >= 0.0 && std::isfinite(p.update.loss.kl_coeff), "kl_coeff",
          FormatYamlDouble(p.update.loss.kl_coeff), "0 <= kl_coeff < inf");
  require(p.update.loss.clip_param >= 0.0 && std::isfinite(p.update.loss.clip_param), "clip_param",
          FormatYamlDouble(p.update.loss.clip_param), "0 <= clip_param < inf");
  require(p.update.loss.vf_clip_param > 0.0, "vf_clip_param", FormatYamlDouble(p.update.loss.vf_clip_param), "> 0");
  require(p.update.loss.vf_loss_coeff >= 0.0 && std::isfinite(p.update.loss.vf_loss_coeff), "vf_loss_coeff",
          FormatYamlDouble(p.update.loss.vf_loss_coeff), "0 <= vf_loss_coeff < inf");
  require(p.update.loss.entropy_coeff >= 0.0 && std::isfinite(p.update.loss.entropy_coeff), "entropy_coeff",
          FormatYamlDouble(p.update.loss.entropy_coeff), "0 <= entropy_coeff < inf");
  const double steps = c.scenario.horizon / c.scenario.policy_period;
  require(std::abs(steps - std::round(steps)) <= 1e-9 * steps, "scenario", "(horizon " + FormatYamlDouble(c.scenario.horizon) +
          " s, policy period " + FormatYamlDouble(c.scenario.policy_period) + " s)", "a horizon of whole policy periods");
}

}  // namespace

void ValidateDockingTrainingConfig(const DockingTrainingConfig& config) {
  ValidateDockingScenario(config.scenario);
  Check(config, [](const char*, const std::string& message) {
    throw std::invalid_argument("training config: " + message);
  });
}

namespace {

using internal::YamlMapReader;
using internal::YamlValue;

// The task: which scenario, what the policy sees, how an exit is detected.
void ReadTask(YamlMapReader& r, DockingTrainingConfig* c) {
  c->scenario_file = r.Optional("scenario", c->scenario_file);
  if (const auto v = r.Find("observation")) {
    c->observation = v->Choice<DockingObservation>({{"full", DockingObservation::kFull}, {"seed", DockingObservation::kSeed}},
                                                   "observation", "full (state, e, e_dot, t/T) or seed (state only)");
  }
  if (const auto v = r.Find("violation_test")) {
    c->exit_test = v->Choice<FunnelExitTest>(
        {{"sampled", FunnelExitTest::kSampledComponents}, {"continuous", FunnelExitTest::kContinuousNorm}},
        "violation test",
        "sampled (the seed's: each component at the sampling instants) or continuous (the Euclidean norm, between "
        "samples too)");
  }
}

// The run's layout and bookkeeping.
void ReadRun(YamlMapReader& r, DockingTrainingConfig* c) {
  c->iterations = r.Optional("iterations", c->iterations);
  c->num_environments = r.Optional("num_environments", c->num_environments);
  c->steps_per_environment = r.Optional("steps_per_environment", c->steps_per_environment);
  c->evaluate_every = r.Optional("evaluate_every", c->evaluate_every);
  c->evaluation_episodes = r.Optional("evaluation_episodes", c->evaluation_episodes);
  c->checkpoint_every = r.Optional("checkpoint_every", c->checkpoint_every);
  c->ppo.seed = r.Optional<std::uint64_t>("seed", c->ppo.seed);
}

// PPO's model and update hyperparameters.
void ReadPpo(YamlMapReader& r, PpoTrainerConfig* p) {
  p->gamma = r.Optional("gamma", p->gamma);
  p->lambda = r.Optional("lambda", p->lambda);
  if (const auto hidden = r.Find("hidden")) {
    // A list longer than any network is refused before its elements are read.
    const std::size_t layers = hidden->node().IsSequence() ? hidden->node().size() : 0;
    if (layers > static_cast<std::size_t>(DockingTrainingLimits::kMaxHiddenLayers)) {
      hidden->Fail("hidden has " + std::to_string(layers) + " layer widths, expected 1 to " +
                   std::to_string(DockingTrainingLimits::kMaxHiddenLayers));
    }
    p->model.hidden.clear();
    for (const YamlValue& width : hidden->Elements("a list of layer widths, e.g. [256, 256]")) {
      p->model.hidden.push_back(width.Int());
    }
  }
  if (const auto v = r.Find("activation")) {
    p->model.activation =
        v->Choice<nn::Activation>({{"tanh", nn::Activation::kTanh}, {"relu", nn::Activation::kRelu}}, "activation",
                                  "tanh or relu");
  }
  p->model.normalize_observations = r.Optional("normalize_observations", p->model.normalize_observations);
  PpoUpdateConfig& u = p->update;
  u.num_epochs = r.Optional("num_epochs", u.num_epochs);
  u.minibatch_size = r.Optional("minibatch_size", u.minibatch_size);
  u.learning_rate = r.Optional("learning_rate", u.learning_rate);
  u.max_grad_norm = r.Optional("max_grad_norm", u.max_grad_norm);
  u.kl_target = r.Optional("kl_target", u.kl_target);
  u.loss.kl_coeff = r.Optional("kl_coeff", u.loss.kl_coeff);
  u.loss.clip_param = r.Optional("clip_param", u.loss.clip_param);
  u.loss.vf_clip_param = r.Optional("vf_clip_param", u.loss.vf_clip_param);
  u.loss.vf_loss_coeff = r.Optional("vf_loss_coeff", u.loss.vf_loss_coeff);
  u.loss.entropy_coeff = r.Optional("entropy_coeff", u.loss.entropy_coeff);
  u.standardize_advantages = r.Optional("standardize_advantages", u.standardize_advantages);
}

}  // namespace

DockingTrainingConfig ParseDockingTrainingConfig(const std::string& yaml, const std::string& source,
                                                 const std::string& base_dir) {
  internal::YamlDocument document(source, "the training config");
  YamlMapReader root = document.Root(yaml);
  DockingTrainingConfig c;
  ReadTask(root, &c);
  ReadRun(root, &c);
  ReadPpo(root, &c.ppo);
  root.RefuseUnknownKeys();
  if (!c.scenario_file.empty()) {
    std::filesystem::path path(c.scenario_file);
    if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
    RequireRegularFile(path.string(), "scenario file");  // LoadDockingScenario refuses directories only
    c.scenario = LoadDockingScenario(path.string());
    c.scenario_file = path.string();
  }
  Check(c, [&document](const char* key, const std::string& message) { document.Fail({key}, message); });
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
  std::ostringstream o;
  const PpoTrainerConfig& p = c.ppo;
  o << "# safedock training config (safedock train --config FILE)\n";
  if (!c.scenario_file.empty()) o << "scenario: " << c.scenario_file << "\n";
  else o << "# scenario: FILE      (default: the seed's scenario, `safedock config`)\n";
  o << "observation: " << (c.observation == DockingObservation::kFull ? "full" : "seed")
    << "   # full: state, e, e_dot, t/T (37); seed: state (18)\n";
  o << "violation_test: " << FunnelExitTestName(c.exit_test)
    << "   # funnel off: sampled (the seed's: |e_i| > 1/phi at the samples) or continuous (|e| = 1/phi, any time)\n";
  o << "iterations: " << c.iterations << "\n";
  o << "num_environments: " << c.num_environments << "\n";
  o << "steps_per_environment: " << c.steps_per_environment << "\n";
  o << "evaluate_every: " << c.evaluate_every << "\n";
  o << "evaluation_episodes: " << c.evaluation_episodes << "\n";
  o << "checkpoint_every: " << c.checkpoint_every << "\n";
  o << "seed: " << p.seed << "\n";
  o << "gamma: " << FormatYamlDouble(p.gamma) << "\n";
  o << "lambda: " << FormatYamlDouble(p.lambda) << "\n";
  o << "hidden: [";
  for (std::size_t i = 0; i < p.model.hidden.size(); ++i) o << (i ? ", " : "") << p.model.hidden[i];
  o << "]\n";
  o << "activation: " << (p.model.activation == nn::Activation::kRelu ? "relu" : "tanh") << "\n";
  o << "normalize_observations: " << (p.model.normalize_observations ? "true" : "false") << "\n";
  o << "num_epochs: " << p.update.num_epochs << "\n";
  o << "minibatch_size: " << p.update.minibatch_size << "\n";
  o << "learning_rate: " << FormatYamlDouble(p.update.learning_rate) << "\n";
  o << "max_grad_norm: " << FormatYamlDouble(p.update.max_grad_norm) << "\n";
  o << "kl_target: " << FormatYamlDouble(p.update.kl_target) << "\n";
  o << "kl_coeff: " << FormatYamlDouble(p.update.loss.kl_coeff) << "   # initial; adapted x1.5 / x0.5\n";
  o << "clip_param: " << FormatYamlDouble(p.update.loss.clip_param) << "\n";
  o << "vf_clip_param: " << FormatYamlDouble(p.update.loss.vf_clip_param) << "\n";
  o << "vf_loss_coeff: " << FormatYamlDouble(p.update.loss.vf_loss_coeff) << "\n";
  o << "entropy_coeff: " << FormatYamlDouble(p.update.loss.entropy_coeff) << "\n";
  o << "standardize_advantages: " << (p.update.standardize_advantages ? "true" : "false") << "\n";
  return o.str();
}

}  // namespace safedock::rl
