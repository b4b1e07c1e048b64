#include "safedock/learning/rl/ppo_update.h"

#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/learning/nn/dense.h"
#include "safedock/learning/nn/diagonal_gaussian.h"
#include "safedock/learning/nn/mlp.h"

namespace safedock::rl {
namespace {

struct Nets {
  nn::Mlp<float> policy{{1, 16, 2}, nn::Activation::kTanh};
  nn::Mlp<float> value{{1, 16, 1}, nn::Activation::kTanh};
  explicit Nets(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    policy.InitOrthogonal(rng, std::sqrt(2.0), 0.01);
    value.InitOrthogonal(rng, std::sqrt(2.0), 1.0);
  }
};

// A contextual bandit: obs ~ U(-1, 1), a ~ pi_old(. | obs) with pi_old the current
// policy; A = +1 where a > old mean, -1 below. Every sample's surrogate gradient then
// pushes the mean up: A (a - mu) / s^2 > 0.
PpoBatch MakeBanditBatch(nn::Mlp<float>& policy, int n, std::mt19937_64& rng) {
  PpoBatch b;
  b.observations.resize(1, n);
  for (int t = 0; t < n; ++t) b.observations(0, t) = 2.0 * nn::UniformUnit(rng) - 1.0;
  const Eigen::MatrixXd out = policy.Forward(b.observations.cast<float>()).cast<double>();
  b.old_mean = out.topRows(1);
  b.old_log_std = out.bottomRows(1);
  b.actions = nn::DiagonalGaussian::Sample(b.old_mean, b.old_log_std, rng);
  b.old_logp = nn::DiagonalGaussian::LogProb(b.old_mean, b.old_log_std, b.actions);
  b.advantages.resize(n);
  b.returns.resize(n);
  for (int t = 0; t < n; ++t) {
    b.advantages(t) = b.actions(0, t) > b.old_mean(0, t) ? 1.0 : -1.0;
    b.returns(t) = b.observations(0, t);  // a learnable value target
  }
  return b;
}

Eigen::VectorXf Params(const nn::Mlp<float>& net) {
  Eigen::VectorXf p;
  net.GetParameters(&p);
  return p;
}

PpoUpdateConfig SmallConfig() {
  PpoUpdateConfig c;
  c.num_epochs = 4;
  c.minibatch_size = 32;
  c.learning_rate = 1e-3;
  return c;
}

TEST_CASE("PpoUpdater moves the bandit policy's mean towards the positive advantages", "[ppo_update]") {
  Nets nets(1);
  std::mt19937_64 rng(2);
  const PpoBatch batch = MakeBanditBatch(nets.policy, 256, rng);
  const PpoUpdateConfig config = SmallConfig();
  const PpoLossResult before = ComputePpoLoss(nets.policy, nets.value, batch, config.loss);
  CHECK(before.kl == Approx(0.0).margin(1e-15));

  PpoUpdater updater(nets.policy, nets.value, config);
  const PpoUpdateStats stats = updater.Update(nets.policy, nets.value, batch, rng);
  CHECK(stats.minibatches == 4 * 8);

  const Eigen::MatrixXd out = nets.policy.Forward(batch.observations.cast<float>()).cast<double>();
  const double mean_change = (out.topRows(1) - batch.old_mean).mean();
  CHECK(mean_change > 0.0);
  const PpoLossResult after = ComputePpoLoss(nets.policy, nets.value, batch, config.loss);
  CHECK(after.total < before.total);
  CHECK(after.surrogate > before.surrogate);
  CHECK(after.kl > 0.0);
  CHECK(std::isfinite(stats.mean_total));
  CHECK(stats.kl_coeff_before == config.loss.kl_coeff);
  CHECK(updater.policy_adam().step_count() == stats.minibatches);
  CHECK(updater.value_adam().step_count() == stats.minibatches);
}

TEST_CASE("PpoUpdater adapts kl_coeff as RLlib", "[ppo_update]") {
  SECTION("large KL after the update: x1.5") {
    Nets nets(3);
    std::mt19937_64 rng(4);
    const PpoBatch batch = MakeBanditBatch(nets.policy, 128, rng);
    PpoUpdateConfig config = SmallConfig();
    config.learning_rate = 0.5;  // huge
    PpoUpdater updater(nets.policy, nets.value, config);
    const PpoUpdateStats stats = updater.Update(nets.policy, nets.value, batch, rng);
    INFO("final KL " << stats.final_kl);
    REQUIRE(stats.final_kl > 2.0 * config.kl_target);
    CHECK(stats.kl_coeff_before == 0.1);
    CHECK(stats.kl_coeff_after == 0.1 * 1.5);
    CHECK(updater.kl_coeff() == 0.1 * 1.5);
  }
  SECTION("tiny KL after the update: x0.5") {
    Nets nets(3);
    std::mt19937_64 rng(4);
    const PpoBatch batch = MakeBanditBatch(nets.policy, 128, rng);
    PpoUpdateConfig config = SmallConfig();
    config.learning_rate = 0.0;  // parameters unchanged: KL = 0
    PpoUpdater updater(nets.policy, nets.value, config);
    const Eigen::VectorXf p0 = Params(nets.policy);
    const PpoUpdateStats stats = updater.Update(nets.policy, nets.value, batch, rng);
    CHECK(Params(nets.policy) == p0);
    REQUIRE(stats.final_kl < 0.5 * config.kl_target);
    CHECK(stats.kl_coeff_after == 0.1 * 0.5);
    // A second update halves again.
    CHECK(updater.Update(nets.policy, nets.value, batch, rng).kl_coeff_after == 0.1 * 0.25);
  }
  SECTION("KL within [kl_target / 2, 2 kl_target]: unchanged") {
    Nets probe(3), nets(3);
    std::mt19937_64 rng(4);
    const PpoBatch batch = MakeBanditBatch(probe.policy, 128, rng);
    PpoUpdateConfig config = SmallConfig();
    PpoUpdater probe_updater(probe.policy, probe.value, config);
    std::mt19937_64 probe_rng(5);
    const double kl = probe_updater.Update(probe.policy, probe.value, batch, probe_rng).final_kl;
    REQUIRE(kl > 0.0);
    // The same update again with kl_target = its KL: the coefficient stays.
    config.kl_target = kl;
    PpoUpdater updater(nets.policy, nets.value, config);
    std::mt19937_64 same_rng(5);
    const PpoUpdateStats stats = updater.Update(nets.policy, nets.value, batch, same_rng);
    CHECK(stats.final_kl == kl);
    CHECK(stats.kl_coeff_after == 0.1);
    // A restored coefficient is used from then on.
    updater.set_kl_coeff(0.3);
    CHECK(updater.kl_coeff() == 0.3);
    CHECK_THROWS_AS(updater.set_kl_coeff(-1.0), std::invalid_argument);
  }
}

TEST_CASE("PpoUpdater gives the same bits on one and on two threads", "[ppo_update]") {
  PpoUpdateConfig config = SmallConfig();
  config.minibatch_size = 24;  // 100 = 4 * 24 + 4: a partial minibatch too
  Nets a(31), b(31);
  std::mt19937_64 batch_rng(32);
  const PpoBatch batch = MakeBanditBatch(a.policy, 100, batch_rng);
  PpoUpdater ua(a.policy, a.value, config), ub(b.policy, b.value, config);
  ub.set_num_threads(2);
  CHECK(ua.num_threads() == 1);
  CHECK(ub.num_threads() == 2);
  CHECK_THROWS_AS(ua.set_num_threads(0), std::invalid_argument);
  std::mt19937_64 ra(33), rb(33);
  for (int k = 0; k < 3; ++k) {
    const PpoUpdateStats sa = ua.Update(a.policy, a.value, batch, ra);
    const PpoUpdateStats sb = ub.Update(b.policy, b.value, batch, rb);
    CHECK(sa.mean_total == sb.mean_total);
    CHECK(sa.final_kl == sb.final_kl);
  }
  CHECK(Params(a.policy) == Params(b.policy));
  CHECK(Params(a.value) == Params(b.value));
  CHECK(ua.policy_adam().second_moment() == ub.policy_adam().second_moment());
  CHECK(ua.value_adam().first_moment() == ub.value_adam().first_moment());
  CHECK(Params(a.policy) != Params(Nets(31).policy));  // it did learn something
}

TEST_CASE("PpoUpdater is deterministic and counts its minibatches", "[ppo_update]") {
  PpoUpdateConfig config = SmallConfig();
  config.num_epochs = 3;
  config.minibatch_size = 16;
  config.max_grad_norm = 0.5;
  Nets a(7), b(7);
  std::mt19937_64 batch_rng(8);
  const PpoBatch batch = MakeBanditBatch(a.policy, 50, batch_rng);  // 50 = 3 * 16 + 2
  PpoUpdater ua(a.policy, a.value, config), ub(b.policy, b.value, config);
  std::mt19937_64 ra(9), rb(9);
  for (int k = 0; k < 2; ++k) {
    const PpoUpdateStats sa = ua.Update(a.policy, a.value, batch, ra);
    const PpoUpdateStats sb = ub.Update(b.policy, b.value, batch, rb);
    CHECK(sa.minibatches == 3 * 4);
    CHECK(sb.minibatches == sa.minibatches);
    CHECK(sa.mean_total == sb.mean_total);
    CHECK(sa.kl_coeff_after == sb.kl_coeff_after);
  }
  CHECK(Params(a.policy) == Params(b.policy));
  CHECK(Params(a.value) == Params(b.value));
  CHECK(ua.policy_adam().first_moment() == ub.policy_adam().first_moment());
  CHECK(ua.value_adam().second_moment() == ub.value_adam().second_moment());
  CHECK(ra() == rb());

  // A minibatch larger than the batch is one minibatch per epoch.
  config.minibatch_size = 1000;
  Nets c(7);
  PpoUpdater uc(c.policy, c.value, config);
  std::mt19937_64 rc(9);
  CHECK(uc.Update(c.policy, c.value, batch, rc).minibatches == 3);
}

TEST_CASE("PpoUpdater with standardized advantages ignores their scale", "[ppo_update]") {
  const PpoUpdateConfig config = SmallConfig();
  Nets a(11), b(11);
  std::mt19937_64 batch_rng(12);
  const PpoBatch batch = MakeBanditBatch(a.policy, 100, batch_rng);
  PpoBatch scaled = batch;
  scaled.advantages *= 10.0;
  scaled.advantages.array() += 3.0;  // a shift is removed as well
  PpoUpdater ua(a.policy, a.value, config), ub(b.policy, b.value, config);
  std::mt19937_64 ra(13), rb(13);
  ua.Update(a.policy, a.value, batch, ra);
  ub.Update(b.policy, b.value, scaled, rb);
  // The standardized advantages agree to ~1e-16 (double); the float gradients and
  // steps may then differ in their last bits, ~1e-7 relative per step.
  const Eigen::VectorXf pa = Params(a.policy), pb = Params(b.policy);
  CHECK((pa - pb).cwiseAbs().maxCoeff() <= 1e-6f);
  CHECK(Params(a.value) == Params(b.value));  // the value loss does not see advantages

  // Without standardization the scale matters.
  PpoUpdateConfig raw = config;
  raw.standardize_advantages = false;
  Nets c(11), d(11);
  PpoUpdater uc(c.policy, c.value, raw), ud(d.policy, d.value, raw);
  std::mt19937_64 rc(13), rd(13);
  uc.Update(c.policy, c.value, batch, rc);
  ud.Update(d.policy, d.value, scaled, rd);
  CHECK((Params(c.policy) - Params(d.policy)).cwiseAbs().maxCoeff() > 1e-6);
}

TEST_CASE("PpoUpdater rejects bad configurations and mismatched networks", "[ppo_update]") {
  Nets nets(1);
  PpoUpdateConfig c;
  c.num_epochs = 0;
  CHECK_THROWS_AS(PpoUpdater(nets.policy, nets.value, c), std::invalid_argument);
  c = {};
  c.minibatch_size = 0;
  CHECK_THROWS_AS(PpoUpdater(nets.policy, nets.value, c), std::invalid_argument);
  c = {};
  c.kl_target = 0.0;
  CHECK_THROWS_AS(PpoUpdater(nets.policy, nets.value, c), std::invalid_argument);

  PpoUpdater updater(nets.policy, nets.value, PpoUpdateConfig{});
  CHECK(updater.kl_coeff() == 0.1);
  nn::Mlp<float> other({1, 8, 2}, nn::Activation::kTanh);
  std::mt19937_64 rng(1);
  const PpoBatch batch = MakeBanditBatch(nets.policy, 10, rng);
  CHECK_THROWS_AS(updater.Update(other, nets.value, batch, rng), std::invalid_argument);
  PpoBatch bad = batch;
  bad.returns.resize(3);
  const Eigen::VectorXf p0 = Params(nets.policy);
  CHECK_THROWS_AS(updater.Update(nets.policy, nets.value, bad, rng), std::invalid_argument);
  CHECK(Params(nets.policy) == p0);
  CHECK(updater.policy_adam().step_count() == 0);
}

}  // namespace
}  // namespace safedock::rl

// Two "processes" as threads, meeting in a reducer (what an MPI all-reduce does):
// each updates on its half of a batch with its own shuffle; with averaged advantage
// statistics, gradients and KL they take identical steps.
namespace safedock::rl {
namespace {

class ThreadReducer final : public BatchReducer {
 public:
  explicit ThreadReducer(int ranks) : ranks_(ranks), slots_(static_cast<std::size_t>(ranks)) {}
  void Average(Eigen::Ref<Eigen::VectorXd> values) const override {
    std::unique_lock<std::mutex> lock(mutex_);
    slots_[static_cast<std::size_t>(Rank())] = values;
    const std::uint64_t generation = generation_;
    if (++arrived_ == ranks_) {
      mean_ = Eigen::VectorXd::Zero(values.size());
      for (const auto& s : slots_) mean_ += s;
      mean_ /= ranks_;
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != generation; });
    }
    values = mean_;
    ++calls_;
  }
  int calls() const { return calls_; }

 private:
  static int& ThreadRank() {
    thread_local int rank = 0;
    return rank;
  }
  int Rank() const { return ThreadRank(); }

 public:
  static void SetThreadRank(int r) { ThreadRank() = r; }

 private:
  int ranks_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  mutable std::vector<Eigen::VectorXd> slots_;
  mutable Eigen::VectorXd mean_;
  mutable int arrived_ = 0;
  mutable std::uint64_t generation_ = 0;
  mutable int calls_ = 0;
};

TEST_CASE("PpoUpdater shared by two processes through a BatchReducer keeps them in lockstep") {
  Nets base(21);
  std::mt19937_64 data(4);
  PpoBatch full = MakeBanditBatch(base.policy, 256, data);
  for (Eigen::Index t = 0; t < 256; ++t) full.advantages[t] = 3.0 * full.advantages[t] + (t < 128 ? 1.0 : -0.5);
  auto half = [&](int r) {
    PpoBatch b;
    const Eigen::Index c = 128 * r;
    b.observations = full.observations.middleCols(c, 128);
    b.actions = full.actions.middleCols(c, 128);
    b.old_logp = full.old_logp.segment(c, 128);
    b.old_mean = full.old_mean.middleCols(c, 128);
    b.old_log_std = full.old_log_std.middleCols(c, 128);
    b.advantages = full.advantages.segment(c, 128);
    b.returns = full.returns.segment(c, 128);
    return b;
  };
  PpoUpdateConfig config;
  config.num_epochs = 3;
  config.minibatch_size = 32;
  ThreadReducer reducer(2);
  Nets a(21), b(21);
  PpoUpdater ua(a.policy, a.value, config), ub(b.policy, b.value, config);
  ua.set_reducer(&reducer);
  ub.set_reducer(&reducer);
  PpoUpdateStats sa, sb;
  std::thread other([&] {
    ThreadReducer::SetThreadRank(1);
    std::mt19937_64 rng(100);
    sb = ub.Update(b.policy, b.value, half(1), rng);
  });
  ThreadReducer::SetThreadRank(0);
  std::mt19937_64 rng(200);  // different shuffles: the ranks still agree
  sa = ua.Update(a.policy, a.value, half(0), rng);
  other.join();
  Eigen::VectorXf pa, pb;
  a.policy.GetParameters(&pa);
  b.policy.GetParameters(&pb);
  CHECK(pa == pb);
  a.value.GetParameters(&pa);
  b.value.GetParameters(&pb);
  CHECK(pa == pb);
  CHECK(sa.final_kl == sb.final_kl);
  CHECK(ua.kl_coeff() == ub.kl_coeff());
  // 2 advantage moments + 2 gradients x 3 epochs x 4 minibatches + 1 KL, per rank.
  CHECK(reducer.calls() == 2 * (2 + 2 * 12 + 1));
  Nets untouched(21);
  untouched.policy.GetParameters(&pb);
  a.policy.GetParameters(&pa);
  CHECK(pa != pb);  // the update did move the policy
}

}  // namespace
}  // namespace safedock::rl
