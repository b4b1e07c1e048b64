#include "safedock/learning/docking/docking_training_config.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace safedock::rl {

DockingTrainingConfig::DockingTrainingConfig() {
  scenario.log_period = 0.0;  // training needs no trajectory log
}

namespace {

std::string Exact(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  std::string s(buffer, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& message) {
  throw std::invalid_argument(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message);
}

// The checks, with the key each is about; `line_of` gives that key's line (0 if unknown).
void Check(const DockingTrainingConfig& c, const std::string& source, const std::function<int(const char*)>& line_of) {
  auto require = [&](bool ok, const char* key, const std::string& value, const char* expected) {
    if (!ok) Fail(source, line_of(key), std::string(key) + " = " + value + " is out of range, expected " + expected);
  };
  const PpoTrainerConfig& p = c.ppo;
  require(c.iterations >= 1, "iterations", std::to_string(c.iterations), ">= 1");
  require(c.num_environments >= 1, "num_environments", std::to_string(c.num_environments), ">= 1");
  require(c.steps_per_environment >= 1, "steps_per_environment", std::to_string(c.steps_per_environment), ">= 1");
  require(c.evaluate_every >= 0, "evaluate_every", std::to_string(c.evaluate_every), ">= 0");
  require(c.evaluation_episodes >= 1, "evaluation_episodes", std::to_string(c.evaluation_episodes), ">= 1");
  require(c.checkpoint_every >= 1, "checkpoint_every", std::to_string(c.checkpoint_every), ">= 1");
  require(p.gamma >= 0.0 && p.gamma <= 1.0, "gamma", Exact(p.gamma), "0 <= gamma <= 1");
  require(p.lambda >= 0.0 && p.lambda <= 1.0, "lambda", Exact(p.lambda), "0 <= lambda <= 1");
  require(!p.model.hidden.empty(), "hidden", "[]", "at least one layer width");
  for (int h : p.model.hidden) require(h >= 1, "hidden", std::to_string(h), "widths >= 1");
  require(p.update.num_epochs >= 1, "num_epochs", std::to_string(p.update.num_epochs), ">= 1");
  require(p.update.minibatch_size >= 1, "minibatch_size", std::to_string(p.update.minibatch_size), ">= 1");
  require(p.update.learning_rate >= 0.0 && std::isfinite(p.update.learning_rate), "learning_rate",
          Exact(p.update.learning_rate), "0 <= learning_rate < inf");
  require(p.update.max_grad_norm >= 0.0 && std::isfinite(p.update.max_grad_norm), "max_grad_norm",
          Exact(p.update.max_grad_norm), "0 <= max_grad_norm < inf (0: off)");
  require(p.update.kl_target > 0.0 && std::isfinite(p.update.kl_target), "kl_target", Exact(p.update.kl_target),
          "0 < kl_target < inf");
  require(p.update.loss.kl_coeff >= 0.0 && std::isfinite(p.update.loss.kl_coeff), "kl_coeff",
          Exact(p.update.loss.kl_coeff), "0 <= kl_coeff < inf");
  require(p.update.loss.clip_param >= 0.0 && std::isfinite(p.update.loss.clip_param), "clip_param",
          Exact(p.update.loss.clip_param), "0 <= clip_param < inf");
  require(p.update.loss.vf_clip_param > 0.0, "vf_clip_param", Exact(p.update.loss.vf_clip_param), "> 0");
  require(p.update.loss.vf_loss_coeff >= 0.0 && std::isfinite(p.update.loss.vf_loss_coeff), "vf_loss_coeff",
          Exact(p.update.loss.vf_loss_coeff), "0 <= vf_loss_coeff < inf");
  require(p.update.loss.entropy_coeff >= 0.0 && std::isfinite(p.update.loss.entropy_coeff), "entropy_coeff",
          Exact(p.update.loss.entropy_coeff), "0 <= entropy_coeff < inf");
  const double steps = c.scenario.horizon / c.scenario.policy_period;
  require(std::abs(steps - std::round(steps)) <= 1e-9 * steps, "scenario", "(horizon " + Exact(c.scenario.horizon) +
          " s, policy period " + Exact(c.scenario.policy_period) + " s)", "a horizon of whole policy periods");
}

}  // namespace

void ValidateDockingTrainingConfig(const DockingTrainingConfig& config) {
  ValidateDockingScenario(config.scenario);
  Check(config, "training config", [](const char*) { return 0; });
}

DockingTrainingConfig ParseDockingTrainingConfig(const std::string& yaml, const std::string& source,
                                                 const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    Fail(source, e.mark.is_null() ? 0 : e.mark.line + 1, "not valid YAML: " + e.msg);
  }
  DockingTrainingConfig c;
  std::map<std::string, int> lines;
  if (root.IsNull()) return c;
  if (!root.IsMap()) Fail(source, root.Mark().line + 1, "expected a map of training settings");
  using Setter = std::function<void(const YAML::Node&, const std::string&, int)>;
  auto as_int = [&](int* out) -> Setter {
    return [&, out](const YAML::Node& n, const std::string& key, int line) {
      try {
        const long long v = n.as<long long>();
        if (v < -(1LL << 31) || v > (1LL << 31) - 1) throw YAML::BadConversion(n.Mark());
        *out = static_cast<int>(v);
      } catch (const YAML::Exception&) {
        Fail(source, line, key + " is " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a scalar")) +
                               ", expected an integer");
      }
    };
  };
  auto as_double = [&](double* out) -> Setter {
    return [&, out](const YAML::Node& n, const std::string& key, int line) {
      try {
        *out = n.as<double>();
      } catch (const YAML::Exception&) {
        Fail(source, line, key + " is " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a scalar")) +
                               ", expected a number");
      }
    };
  };
  auto as_bool = [&](bool* out) -> Setter {
    return [&, out](const YAML::Node& n, const std::string& key, int line) {
      try {
        *out = n.as<bool>();
      } catch (const YAML::Exception&) {
        Fail(source, line, key + " is " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a scalar")) +
                               ", expected true or false");
      }
    };
  };
  std::uint64_t seed = 0;
  const std::map<std::string, Setter> fields = {
      {"scenario",
       [&](const YAML::Node& n, const std::string& key, int line) {
         if (!n.IsScalar()) Fail(source, line, key + " must be the path of a scenario YAML file");
         c.scenario_file = n.Scalar();
       }},
      {"observation",
       [&](const YAML::Node& n, const std::string& key, int line) {
         const std::string v = n.IsScalar() ? n.Scalar() : "";
         if (v == "full") c.observation = DockingObservation::kFull;
         else if (v == "seed") c.observation = DockingObservation::kSeed;
         else Fail(source, line, key + " is '" + v + "', expected full (state, e, e_dot, t/T) or seed (state only)");
       }},
      {"violation_test",
       [&](const YAML::Node& n, const std::string& key, int line) {
         const std::string v = n.IsScalar() ? n.Scalar() : "";
         if (v == "sampled") c.exit_test = FunnelExitTest::kSampledComponents;
         else if (v == "continuous") c.exit_test = FunnelExitTest::kContinuousNorm;
         else Fail(source, line, key + " is '" + v + "', expected sampled (the seed's: each component at the "
                                 "sampling instants) or continuous (the Euclidean norm, between samples too)");
       }},
      {"iterations", as_int(&c.iterations)},
      {"num_environments", as_int(&c.num_environments)},
      {"steps_per_environment", as_int(&c.steps_per_environment)},
      {"evaluate_every", as_int(&c.evaluate_every)},
      {"evaluation_episodes", as_int(&c.evaluation_episodes)},
      {"checkpoint_every", as_int(&c.checkpoint_every)},
      {"seed",
       [&](const YAML::Node& n, const std::string& key, int line) {
         try {
           seed = n.as<std::uint64_t>();
         } catch (const YAML::Exception&) {
           Fail(source, line, key + " is '" + (n.IsScalar() ? n.Scalar() : "") + "', expected an integer >= 0");
         }
       }},
      {"gamma", as_double(&c.ppo.gamma)},
      {"lambda", as_double(&c.ppo.lambda)},
      {"hidden",
       [&](const YAML::Node& n, const std::string& key, int line) {
         if (!n.IsSequence()) Fail(source, line, key + " must be a list of layer widths, e.g. [256, 256]");
         c.ppo.model.hidden.clear();
         for (const auto& w : n) {
           int width = 0;
           as_int(&width)(w, key, line);
           c.ppo.model.hidden.push_back(width);
         }
       }},
      {"activation",
       [&](const YAML::Node& n, const std::string& key, int line) {
         const std::string v = n.IsScalar() ? n.Scalar() : "";
         if (v == "tanh") c.ppo.model.activation = nn::Activation::kTanh;
         else if (v == "relu") c.ppo.model.activation = nn::Activation::kRelu;
         else Fail(source, line, key + " is '" + v + "', expected tanh or relu");
       }},
      {"normalize_observations", as_bool(&c.ppo.model.normalize_observations)},
      {"num_epochs", as_int(&c.ppo.update.num_epochs)},
      {"minibatch_size", as_int(&c.ppo.update.minibatch_size)},
      {"learning_rate", as_double(&c.ppo.update.learning_rate)},
      {"max_grad_norm", as_double(&c.ppo.update.max_grad_norm)},
      {"kl_target", as_double(&c.ppo.update.kl_target)},
      {"kl_coeff", as_double(&c.ppo.update.loss.kl_coeff)},
      {"clip_param", as_double(&c.ppo.update.loss.clip_param)},
      {"vf_clip_param", as_double(&c.ppo.update.loss.vf_clip_param)},
      {"vf_loss_coeff", as_double(&c.ppo.update.loss.vf_loss_coeff)},
      {"entropy_coeff", as_double(&c.ppo.update.loss.entropy_coeff)},
      {"standardize_advantages", as_bool(&c.ppo.update.standardize_advantages)},
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const int line = kv.first.Mark().line + 1;
    const auto it = fields.find(key);
    if (it == fields.end()) {
      std::string known;
      for (const auto& [k, f] : fields) known += (known.empty() ? "" : ", ") + k;
      Fail(source, line, "unknown key '" + key + "', expected one of: " + known);
    }
    lines[key] = line;
    it->second(kv.second, key, line);
  }
  c.ppo.seed = seed;
  if (!c.scenario_file.empty()) {
    std::filesystem::path path(c.scenario_file);
    if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
    c.scenario = LoadDockingScenario(path.string());
    c.scenario_file = path.string();
  }
  Check(c, source, [&](const char* key) {
    const auto it = lines.find(key);
    return it == lines.end() ? 0 : it->second;
  });
  return c;
}

DockingTrainingConfig LoadDockingTrainingConfig(const std::string& path) {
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
  o << "gamma: " << Exact(p.gamma) << "\n";
  o << "lambda: " << Exact(p.lambda) << "\n";
  o << "hidden: [";
  for (std::size_t i = 0; i < p.model.hidden.size(); ++i) o << (i ? ", " : "") << p.model.hidden[i];
  o << "]\n";
  o << "activation: " << (p.model.activation == nn::Activation::kRelu ? "relu" : "tanh") << "\n";
  o << "normalize_observations: " << (p.model.normalize_observations ? "true" : "false") << "\n";
  o << "num_epochs: " << p.update.num_epochs << "\n";
  o << "minibatch_size: " << p.update.minibatch_size << "\n";
  o << "learning_rate: " << Exact(p.update.learning_rate) << "\n";
  o << "max_grad_norm: " << Exact(p.update.max_grad_norm) << "\n";
  o << "kl_target: " << Exact(p.update.kl_target) << "\n";
  o << "kl_coeff: " << Exact(p.update.loss.kl_coeff) << "   # initial; adapted x1.5 / x0.5\n";
  o << "clip_param: " << Exact(p.update.loss.clip_param) << "\n";
  o << "vf_clip_param: " << Exact(p.update.loss.vf_clip_param) << "\n";
  o << "vf_loss_coeff: " << Exact(p.update.loss.vf_loss_coeff) << "\n";
  o << "entropy_coeff: " << Exact(p.update.loss.entropy_coeff) << "\n";
  o << "standardize_advantages: " << (p.update.standardize_advantages ? "true" : "false") << "\n";
  return o.str();
}

}  // namespace safedock::rl
