#include "safedock/learning/docking/learned_policy.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/nn/dense.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {

namespace {

// One thread's forward pass: the layer activations of a batch of one.
struct Workspace {
  Eigen::MatrixXd raw, input, mean, log_std;
};

}  // namespace

LearnedPolicy::LearnedPolicy(std::shared_ptr<const ActorCritic> model, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, bool deterministic)
    : model_(std::move(model)), lower_(lower), upper_(upper), deterministic_(deterministic) {
  if (!model_) throw std::invalid_argument("LearnedPolicy: the model is null");
  const int d = model_->action_size();
  if (lower_.size() != d || upper_.size() != d) {
    throw std::invalid_argument("LearnedPolicy: the action bounds have sizes " + std::to_string(lower_.size()) +
                                " and " + std::to_string(upper_.size()) + ", the model acts on " + std::to_string(d));
  }
  for (int i = 0; i < d; ++i) {
    if (!(lower_[i] < upper_[i]) || !std::isfinite(lower_[i]) || !std::isfinite(upper_[i])) {
      throw std::invalid_argument("LearnedPolicy: action bound " + std::to_string(i) + " is [" +
                                  std::to_string(lower_[i]) + ", " + std::to_string(upper_[i]) +
                                  "], expected finite lower < upper");
    }
  }
}

void LearnedPolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
                        Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("LearnedPolicy::Act", observation.size(), action.size());
  thread_local Workspace w;
  w.raw = observation;  // a matrix of one column, as a batch of one environment
  model_->Preprocess(w.raw, &w.input);
  // The same inference as the training's collection and evaluations (Mlp::Infer), so
  // that this block acts exactly as RunEpisodes does.
  model_->Distribution(w.input, &w.mean, &w.log_std);
  const int d = action_size();
  for (int i = 0; i < d; ++i) {
    const double mean = w.mean(i, 0);
    const double z = deterministic_ ? 0.0 : nn::StandardNormal(rng);
    const double a = mean + std::exp(w.log_std(i, 0)) * z;
    if (!std::isfinite(a)) {
      throw std::runtime_error("LearnedPolicy::Act: the policy network produced a non-finite action (entry " +
                               std::to_string(i) + ")");
    }
    const double c = a < -1.0 ? -1.0 : (a > 1.0 ? 1.0 : a);
    action[i] = lower_[i] + 0.5 * (c + 1.0) * (upper_[i] - lower_[i]);
  }
}

std::uint64_t TrainedDockingPolicy::EpisodeSeed(std::uint64_t seed, int episode) {
  return EpisodeNoiseSeed(seed, static_cast<std::uint64_t>(episode));
}

namespace {

// The section `name` of `checkpoint`; throws if it holds nothing but blanks and YAML
// comments: an empty scenario or config would parse as the defaults, and the policy
// would run on what it was not trained on.
const std::string& NonEmptySection(const Checkpoint& checkpoint, const char* name) {
  const std::string& text = checkpoint.Get(name);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#' && line.compare(first, 3, "---") != 0) return text;
  }
  throw std::runtime_error("checkpoint '" + checkpoint.source() + "' section '" + name +
                           "' is empty, expected the training's " + name + " (as `safedock train` writes it)");
}

}  // namespace

TrainedDockingPolicy LoadTrainedDockingPolicy(const std::string& path, bool deterministic) {
  return ReadTrainedDockingPolicy(Checkpoint::Load(path), deterministic);
}

TrainedDockingPolicy ReadTrainedDockingPolicy(const Checkpoint& checkpoint, bool deterministic) {
  const std::string& path = checkpoint.source();
  checkpoint.RequireKind("safedock-docking-training");
  const DockingTrainingConfig config =
      ParseDockingTrainingConfig(NonEmptySection(checkpoint, "config"), path + " [config]", "");
  TrainedDockingPolicy t;
  t.scenario = ParseDockingScenario(NonEmptySection(checkpoint, "scenario"), path + " [scenario]");
  t.observation = config.observation;
  t.exit_test = config.exit_test;
  std::istringstream model_text(checkpoint.Get("model"));
  auto model = [&] {
    try {
      return std::make_shared<const ActorCritic>(ActorCritic::Read(model_text));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("checkpoint '" + path + "' section 'model': " + e.what());
    }
    throw std::logic_error("unreachable");
  }();
  const int observed = DockingDiagram::ObservationSize(t.observation);
  if (model->observation_size() != observed || model->action_size() != 9) {
    throw std::runtime_error(path + ": the policy maps " + std::to_string(model->observation_size()) + " -> " +
                             std::to_string(model->action_size()) + ", its config's observation gives " +
                             std::to_string(observed) + " -> 9");
  }
  t.evaluation_seed = DockingEvaluationSeed(config.ppo.seed);
  std::istringstream learner(checkpoint.Get("learner"));
  std::string word;
  while (learner >> word) {
    if (word == "iteration") learner >> t.iteration;
  }
  if (t.iteration < 0) {
    throw std::runtime_error("checkpoint '" + path + "' section 'learner': iteration = " + std::to_string(t.iteration) +
                             " is negative, expected >= 0");
  }
  t.policy = std::make_shared<const LearnedPolicy>(std::move(model), t.scenario.action_lower, t.scenario.action_upper,
                                                   deterministic);
  return t;
}

}  // namespace safedock::rl
