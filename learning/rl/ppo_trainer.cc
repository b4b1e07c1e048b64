#include "safedock/learning/rl/ppo_trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "safedock/learning/nn/text_io.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/derive_seed.h"

namespace safedock::rl {

namespace {

constexpr std::uint64_t kShuffleStream = 1ULL << 62;

ActorCritic MakeModel(const PpoTrainerConfig& config, int observation_size, int action_size) {
  if (!(config.gamma >= 0.0 && config.gamma <= 1.0)) {
    throw std::invalid_argument("PpoTrainer: gamma must be in [0, 1], got " + std::to_string(config.gamma));
  }
  if (!(config.lambda >= 0.0 && config.lambda <= 1.0)) {
    throw std::invalid_argument("PpoTrainer: lambda must be in [0, 1], got " + std::to_string(config.lambda));
  }
  std::mt19937_64 rng(DeriveSeed({config.seed, 0xA11CEULL}));
  return ActorCritic(observation_size, action_size, config.model, rng);
}

std::string Text(double x) {
  std::ostringstream os;
  nn::detail::WriteExactDouble(os, x);
  return os.str();
}

}  // namespace

double IterationStats::Metric(const std::string& name) const {
  for (const auto& [n, v] : metric_means) {
    if (n == name) return v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

PpoTrainer::PpoTrainer(const PpoTrainerConfig& config, int observation_size, int action_size)
    : config_(config),
      model_(MakeModel(config, observation_size, action_size)),
      updater_(model_.policy(), model_.value(), config.update) {}

IterationStats PpoTrainer::RunIteration(RolloutCollector& collector) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int k = iteration_ + 1;
  collector.Collect(model_, static_cast<std::uint64_t>(k), &rollout_);
  const auto t1 = Clock::now();
  if (config_.model.normalize_observations) model_.normalizer().Update(rollout_.raw_observations);
  const GaeResult gae = ComputeGae(rollout_.transitions, config_.gamma, config_.lambda);
  const Eigen::Index n = rollout_.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    rollout_.batch.advantages[j] = gae.advantages[static_cast<std::size_t>(j)];
    rollout_.batch.returns[j] = gae.returns[static_cast<std::size_t>(j)];
  }
  std::mt19937_64 shuffle(DeriveSeed({config_.seed, static_cast<std::uint64_t>(k), kShuffleStream}));
  IterationStats stats;
  stats.update = updater_.Update(model_.policy(), model_.value(), rollout_.batch, shuffle);
  const auto t2 = Clock::now();
  iteration_ = k;
  total_samples_ += static_cast<long>(n);
  stats.iteration = k;
  stats.samples = static_cast<long>(n);
  stats.total_samples = total_samples_;
  stats.episodes = static_cast<int>(rollout_.episodes.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  stats.mean_return = nan;
  stats.mean_length = nan;
  if (!rollout_.episodes.empty()) {
    double ret = 0.0, len = 0.0;
    std::vector<std::string> order;
    std::map<std::string, double> sums;
    for (const EpisodeRecord& e : rollout_.episodes) {
      ret += e.episode_return;
      len += e.length;
      for (const auto& [name, value] : e.metrics) {
        if (!sums.count(name)) order.push_back(name);
        sums[name] += value;
      }
    }
    const double m = static_cast<double>(rollout_.episodes.size());
    stats.mean_return = ret / m;
    stats.mean_length = len / m;
    for (const auto& name : order) stats.metric_means.emplace_back(name, sums[name] / m);
  }
  stats.episode_records = rollout_.episodes;
  stats.collect_seconds = std::chrono::duration<double>(t1 - t0).count();
  stats.update_seconds = std::chrono::duration<double>(t2 - t1).count();
  return stats;
}

void PpoTrainer::AddToCheckpoint(Checkpoint* checkpoint) const {
  std::ostringstream learner;
  learner << "safedock-ppo-learner 1\niteration " << iteration_ << "\nsamples " << total_samples_ << "\nkl_coeff "
          << Text(updater_.kl_coeff()) << "\nend\n";
  checkpoint->Add("learner", learner.str());
  std::ostringstream model;
  model_.Write(model);
  checkpoint->Add("model", model.str());
  std::ostringstream pa, va;
  updater_.policy_adam().Write(pa);
  updater_.value_adam().Write(va);
  checkpoint->Add("policy_adam", pa.str());
  checkpoint->Add("value_adam", va.str());
}

void PpoTrainer::RestoreFromCheckpoint(const Checkpoint& checkpoint) {
  auto fail = [&checkpoint](const std::string& section, const std::string& why) -> void {
    throw std::runtime_error("checkpoint '" + checkpoint.source() + "' section '" + section + "': " + why);
  };
  int iteration = 0;
  long samples = 0;
  double kl = 0.0;
  {
    std::istringstream is(checkpoint.Get("learner"));
    try {
      nn::detail::TokenReader in(is, "learner");
      in.Expect("safedock-ppo-learner");
      if (in.NextInteger("version") != 1) in.Fail("unsupported version (this build reads 1)");
      in.Expect("iteration");
      iteration = static_cast<int>(in.NextInteger("iteration"));
      in.Expect("samples");
      samples = static_cast<long>(in.NextInteger("samples"));
      in.Expect("kl_coeff");
      kl = in.NextDouble("kl_coeff");
      in.ExpectEnd();
    } catch (const std::runtime_error& e) {
      fail("learner", e.what());
    }
    if (iteration < 0) fail("learner", "iteration = " + std::to_string(iteration) + " is negative, expected >= 0");
    if (samples < 0) fail("learner", "samples = " + std::to_string(samples) + " is negative, expected >= 0");
    if (!(kl >= 0.0) || !std::isfinite(kl)) fail("learner", "kl_coeff = " + std::to_string(kl) + ", expected 0 <= kl_coeff < inf");
  }
  std::istringstream ms(checkpoint.Get("model"));
  ActorCritic model = [&] {
    try {
      return ActorCritic::Read(ms);
    } catch (const std::runtime_error& e) {
      fail("model", e.what());
    }
    throw std::logic_error("unreachable");
  }();
  if (model.policy().sizes() != model_.policy().sizes() || model.value().sizes() != model_.value().sizes() ||
      model.config().activation != model_.config().activation ||
      model.config().normalize_observations != model_.config().normalize_observations) {
    fail("model", "the networks do not match this configuration (sizes, activation or observation normalisation)");
  }
  auto read_adam = [&](const char* name, int expected) {
    std::istringstream is(checkpoint.Get(name));
    try {
      return nn::Adam<float>::Read(is, expected);
    } catch (const std::runtime_error& e) {
      fail(name, e.what());
    }
    throw std::logic_error("unreachable");
  };
  nn::Adam<float> policy_adam = read_adam("policy_adam", model_.policy().num_parameters());
  nn::Adam<float> value_adam = read_adam("value_adam", model_.value().num_parameters());
  model_ = std::move(model);
  updater_.policy_adam() = std::move(policy_adam);
  updater_.value_adam() = std::move(value_adam);
  updater_.set_kl_coeff(kl);
  iteration_ = iteration;
  total_samples_ = samples;
}

}  // namespace safedock::rl
