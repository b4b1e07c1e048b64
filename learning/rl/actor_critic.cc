#include "safedock/learning/rl/actor_critic.h"

#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "safedock/learning/nn/text_io.h"

namespace safedock::rl {

namespace {

std::vector<int> Sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> sizes{in};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(out);
  return sizes;
}

}  // namespace

ActorCritic::ActorCritic(int observation_size, int action_size, const ActorCriticConfig& config, std::mt19937_64& rng)
    : config_(config),
      policy_(Sizes(observation_size, config.hidden, 2 * action_size), config.activation),
      value_(Sizes(observation_size, config.hidden, 1), config.activation),
      normalizer_(observation_size) {
  if (observation_size < 1 || action_size < 1) {
    throw std::invalid_argument("ActorCritic: sizes must be >= 1, got " + std::to_string(observation_size) + " -> " +
                                std::to_string(action_size));
  }
  policy_.InitOrthogonal(rng, std::sqrt(2.0), 0.01);
  value_.InitOrthogonal(rng, std::sqrt(2.0), 1.0);
}

ActorCritic::ActorCritic(ActorCriticConfig config, Network policy, Network value, RunningMeanStd normalizer)
    : config_(std::move(config)), policy_(std::move(policy)), value_(std::move(value)), normalizer_(std::move(normalizer)) {}

void ActorCritic::Preprocess(const Eigen::Ref<const Eigen::MatrixXd>& raw, Eigen::MatrixXd* input) const {
  if (raw.rows() != observation_size()) {
    throw std::invalid_argument("ActorCritic: observations have " + std::to_string(raw.rows()) + " rows, expected " +
                                std::to_string(observation_size()));
  }
  input->resize(raw.rows(), raw.cols());
  if (!config_.normalize_observations) {
    *input = raw;
    return;
  }
  for (Eigen::Index j = 0; j < raw.cols(); ++j) normalizer_.Normalize(raw.col(j), input->col(j));
}

namespace {

// Infer's buffers for the calling thread.
struct Inference {
  ActorCritic::Network::InferenceWorkspace workspace;
  ActorCritic::Network::Matrix input, output;
};

Inference& ThreadInference() {
  thread_local Inference inference;
  return inference;
}

}  // namespace

void ActorCritic::Distribution(const Eigen::Ref<const Eigen::MatrixXd>& input, Eigen::MatrixXd* mean,
                               Eigen::MatrixXd* log_std) const {
  Inference& f = ThreadInference();
  f.input = input.cast<float>();
  policy_.Infer(f.input, &f.workspace, &f.output);
  const int d = action_size();
  *mean = f.output.topRows(d).cast<double>();
  *log_std = f.output.bottomRows(d).cast<double>();
}

void ActorCritic::Values(const Eigen::Ref<const Eigen::MatrixXd>& input, Eigen::VectorXd* values) const {
  Inference& f = ThreadInference();
  f.input = input.cast<float>();
  value_.Infer(f.input, &f.workspace, &f.output);
  *values = f.output.row(0).transpose().cast<double>();
}

void ActorCritic::Write(std::ostream& os) const {
  os << "safedock-actor-critic 1\n";
  os << "normalize_observations " << (config_.normalize_observations ? 1 : 0) << "\n";
  policy_.Write(os);
  value_.Write(os);
  normalizer_.Write(os);
  os << "end\n";
}

ActorCritic ActorCritic::Read(std::istream& is) {
  nn::detail::TokenReader in(is, "ActorCritic");
  in.Expect("safedock-actor-critic");
  const auto version = in.NextInteger("version");
  if (version != 1) in.Fail("unsupported version " + std::to_string(version) + " (this build reads 1)");
  in.Expect("normalize_observations");
  const auto normalize = in.NextInteger("normalize_observations");
  if (normalize != 0 && normalize != 1) in.Fail("normalize_observations must be 0 or 1");
  Network policy = Network::Read(is);
  Network value = Network::Read(is);
  RunningMeanStd normalizer = RunningMeanStd::Read(is);
  in.ExpectEnd();
  if (policy.out_dim() % 2 != 0 || value.out_dim() != 1 || policy.in_dim() != value.in_dim() ||
      normalizer.mean().size() != policy.in_dim()) {
    in.Fail("inconsistent sizes: policy " + std::to_string(policy.in_dim()) + " -> " + std::to_string(policy.out_dim()) +
            " (expected an even output: mean and log std), value " + std::to_string(value.in_dim()) + " -> " +
            std::to_string(value.out_dim()) + " (expected 1), observation normaliser of " +
            std::to_string(normalizer.mean().size()) + " (expected the networks' input size)");
  }
  ActorCriticConfig config;
  config.normalize_observations = normalize == 1;
  config.activation = policy.hidden_activation();
  config.hidden.assign(policy.sizes().begin() + 1, policy.sizes().end() - 1);
  return ActorCritic(std::move(config), std::move(policy), std::move(value), std::move(normalizer));
}

}  // namespace safedock::rl
