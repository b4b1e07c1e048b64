#include "safedock/learning/rl/ppo_update.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "safedock/common/thread_pool.h"

namespace safedock::rl {
namespace {

const PpoUpdateConfig& CheckConfig(const PpoUpdateConfig& c) {
  if (c.num_epochs < 1) throw std::invalid_argument("PpoUpdater: num_epochs must be >= 1");
  if (c.minibatch_size < 1) throw std::invalid_argument("PpoUpdater: minibatch_size must be >= 1");
  if (!(c.learning_rate >= 0.0)) throw std::invalid_argument("PpoUpdater: learning_rate must be >= 0");
  if (!(c.max_grad_norm >= 0.0)) throw std::invalid_argument("PpoUpdater: max_grad_norm must be >= 0");
  if (!(c.kl_target > 0.0)) throw std::invalid_argument("PpoUpdater: kl_target must be > 0");
  if (!(c.loss.kl_coeff >= 0.0)) throw std::invalid_argument("PpoUpdater: loss.kl_coeff must be >= 0");
  return c;
}

nn::AdamOptions Options(const PpoUpdateConfig& c) {
  nn::AdamOptions o;
  o.learning_rate = c.learning_rate;
  o.max_grad_norm = c.max_grad_norm;
  return o;
}

// Uniform integer in [0, bound], unbiased (rejects the low 2^64 mod range values of
// the raw 64-bit draw) and independent of the standard library.
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t range = bound + 1;
  if (range == 0) return rng();  // bound = 2^64 - 1
  const std::uint64_t threshold = (0 - range) % range;  // 2^64 mod range
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % range;
  }
}

void Resize(PpoBatch* b, Eigen::Index d_obs, Eigen::Index d_act, Eigen::Index n) {
  b->observations.resize(d_obs, n);
  b->actions.resize(d_act, n);
  b->old_logp.resize(n);
  b->old_mean.resize(d_act, n);
  b->old_log_std.resize(d_act, n);
  b->advantages.resize(n);
  b->returns.resize(n);
}

void Accumulate(const PpoLossResult& r, PpoUpdateStats* s) {
  s->mean_total += r.total;
  s->mean_surrogate += r.surrogate;
  s->mean_kl += r.kl;
  s->mean_entropy += r.entropy;
  s->mean_value_loss += r.value_loss;
  s->mean_clip_fraction += r.clip_fraction;
}

}  // namespace

PpoUpdater::PpoUpdater(const Network& policy, const Network& value, const PpoUpdateConfig& config)
    : config_(CheckConfig(config)),
      policy_adam_(policy.num_parameters(), Options(config)),
      value_adam_(value.num_parameters(), Options(config)),
      kl_coeff_(config.loss.kl_coeff) {}

PpoUpdater::~PpoUpdater() = default;
PpoUpdater::PpoUpdater(PpoUpdater&&) noexcept = default;
PpoUpdater& PpoUpdater::operator=(PpoUpdater&&) noexcept = default;

void PpoUpdater::set_num_threads(int num_threads) {
  if (num_threads < 1) {
    throw std::invalid_argument("PpoUpdater: num_threads must be >= 1, got " + std::to_string(num_threads));
  }
  pool_ = num_threads >= 2 ? std::make_unique<ThreadPool>(2) : nullptr;
}

int PpoUpdater::num_threads() const { return pool_ ? pool_->num_threads() : 1; }

void PpoUpdater::set_kl_coeff(double kl_coeff) {
  if (!(kl_coeff >= 0.0)) throw std::invalid_argument("PpoUpdater::set_kl_coeff: must be >= 0");
  kl_coeff_ = kl_coeff;
}

void PpoUpdater::Gather(const PpoBatch& batch, const std::vector<Eigen::Index>& idx, std::size_t begin,
                        PpoBatch* mb) const {
  const Eigen::Index m = mb->observations.cols();
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index t = idx[begin + static_cast<std::size_t>(k)];
    mb->observations.col(k) = batch.observations.col(t);
    mb->actions.col(k) = batch.actions.col(t);
    mb->old_logp(k) = batch.old_logp(t);
    mb->old_mean.col(k) = batch.old_mean.col(t);
    mb->old_log_std.col(k) = batch.old_log_std.col(t);
    mb->advantages(k) = advantages_(t);
    mb->returns(k) = batch.returns(t);
  }
}

void PpoUpdater::StandardizeAdvantages(const PpoBatch& batch) {
  // Over the whole train batch (RLlib: standardized()).
  const Eigen::Index n = batch.advantages.size();
  advantages_ = batch.advantages;
  if (!config_.standardize_advantages) return;
  // Two passes, each averaged over all processes' equal shares: the mean, then the
  // population variance about it.
  Eigen::VectorXd moment = Eigen::VectorXd::Constant(1, advantages_.mean());
  if (reducer_ != nullptr) reducer_->Average(moment);
  advantages_.array() -= moment[0];
  moment[0] = advantages_.squaredNorm() / static_cast<double>(n);
  if (reducer_ != nullptr) reducer_->Average(moment);
  advantages_ /= std::max(std::sqrt(moment[0]), 1e-8);
}

// One SGD step on a minibatch: each network's loss half, gradient and Adam step.
// With a reducer the gradients are averaged across processes first, in a fixed
// order (policy, then value) on the calling thread.
void PpoUpdater::Step(Network& policy, Network& value, const PpoBatch& minibatch, const PpoLossConfig& loss,
                      PpoUpdateStats* stats) {
  PpoLossResult policy_result, value_result;
  const bool step_inside = reducer_ == nullptr;
  const auto half = [&](int which) {
    if (which == 0) {
      policy_result = ComputePolicyLoss(policy, minibatch, loss);
      policy.GetGradients(&policy_grad_);
      if (step_inside) {
        policy_adam_.Step(policy_params_, policy_grad_);
        policy.SetParameters(policy_params_);
      }
    } else {
      value_result = ComputeValueLoss(value, minibatch, loss);
      value.GetGradients(&value_grad_);
      if (step_inside) {
        value_adam_.Step(value_params_, value_grad_);
        value.SetParameters(value_params_);
      }
    }
  };
  if (pool_) {
    pool_->ParallelFor(2, half);
  } else {
    half(0);
    half(1);
  }
  if (!step_inside) {
    for (Network::Vector* grad : {&policy_grad_, &value_grad_}) {
      reduce_ = grad->cast<double>();
      reducer_->Average(reduce_);
      *grad = reduce_.cast<float>();
    }
    policy_adam_.Step(policy_params_, policy_grad_);
    value_adam_.Step(value_params_, value_grad_);
    policy.SetParameters(policy_params_);
    value.SetParameters(value_params_);
  }
  PpoLossResult r = policy_result;
  r.value_loss = value_result.value_loss;
  r.total += value_result.total;
  Accumulate(r, stats);
  ++stats->minibatches;
}

PpoUpdateStats PpoUpdater::Update(Network& policy, Network& value, const PpoBatch& batch, std::mt19937_64& rng) {
  if (policy.num_parameters() != policy_adam_.num_parameters()) {
    throw std::invalid_argument("PpoUpdater::Update: policy has " + std::to_string(policy.num_parameters()) +
                                " parameters, the Adam " + std::to_string(policy_adam_.num_parameters()));
  }
  if (value.num_parameters() != value_adam_.num_parameters()) {
    throw std::invalid_argument("PpoUpdater::Update: value net has " + std::to_string(value.num_parameters()) +
                                " parameters, the Adam " + std::to_string(value_adam_.num_parameters()));
  }
  const Eigen::Index n = batch.observations.cols();
  const Eigen::Index d_obs = batch.observations.rows();
  const Eigen::Index d_act = batch.actions.rows();
  if (n == 0) throw std::invalid_argument("PpoUpdater::Update: empty batch");
  if (batch.advantages.size() != n) throw std::invalid_argument("PpoUpdater::Update: advantages size != batch size");
  // The remaining shapes are checked by CheckPpoInputs below, before any update, so a
  // bad batch leaves the networks and the optimizers untouched.

  PpoLossConfig loss = config_.loss;
  loss.kl_coeff = kl_coeff_;
  CheckPpoInputs(policy, value, batch, loss);  // a bad batch changes nothing
  StandardizeAdvantages(batch);

  const Eigen::Index mb = std::min<Eigen::Index>(config_.minibatch_size, n);
  const Eigen::Index tail = n % mb;
  Resize(&minibatch_, d_obs, d_act, mb);
  Resize(&tail_, d_obs, d_act, tail);
  indices_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index t = 0; t < n; ++t) indices_[static_cast<std::size_t>(t)] = t;

  policy.GetParameters(&policy_params_);
  value.GetParameters(&value_params_);

  PpoUpdateStats stats;
  stats.kl_coeff_before = kl_coeff_;
  for (int epoch = 0; epoch < config_.num_epochs; ++epoch) {
    for (std::size_t i = indices_.size() - 1; i > 0; --i) {
      std::swap(indices_[i], indices_[UniformIndex(rng, i)]);
    }
    for (Eigen::Index begin = 0; begin < n; begin += mb) {
      PpoBatch* b = n - begin >= mb ? &minibatch_ : &tail_;
      Gather(batch, indices_, static_cast<std::size_t>(begin), b);
      Step(policy, value, *b, loss, &stats);
    }
  }
  const double inv = 1.0 / static_cast<double>(stats.minibatches);
  stats.mean_total *= inv;
  stats.mean_surrogate *= inv;
  stats.mean_kl *= inv;
  stats.mean_entropy *= inv;
  stats.mean_value_loss *= inv;
  stats.mean_clip_fraction *= inv;

  // The KL of the whole batch under the updated policy (it does not depend on the
  // advantages, so the batch is used as given), a minibatch of columns at a time.
  stats.final_kl = MeanKl(policy, batch, static_cast<int>(mb));
  if (reducer_ != nullptr) {
    Eigen::VectorXd kl = Eigen::VectorXd::Constant(1, stats.final_kl);
    reducer_->Average(kl);
    stats.final_kl = kl[0];
  }
  if (stats.final_kl > 2.0 * config_.kl_target) {
    kl_coeff_ *= 1.5;
  } else if (stats.final_kl < 0.5 * config_.kl_target) {
    kl_coeff_ *= 0.5;
  }
  stats.kl_coeff_after = kl_coeff_;
  return stats;
}

}  // namespace safedock::rl
