#include "safedock/learning/rl/ppo_loss.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/learning/nn/mlp.h"

namespace safedock::rl {
namespace {

constexpr int kObs = 3;
constexpr int kAct = 2;
constexpr int kN = 7;
const double kLog2Pi = std::log(2.0 * std::numbers::pi);

// An independent forward pass of a one-hidden-layer tanh Mlp<double>, from its weights.
Eigen::MatrixXd ForwardByHand(const nn::Mlp<double>& net, const Eigen::MatrixXd& x) {
  const nn::Dense<double>& l0 = net.layer(0);
  const nn::Dense<double>& l1 = net.layer(1);
  Eigen::MatrixXd y(l1.out_dim(), x.cols());
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    std::vector<double> h(static_cast<size_t>(l0.out_dim()));
    for (int j = 0; j < l0.out_dim(); ++j) {
      double z = l0.bias()(j);
      for (int k = 0; k < l0.in_dim(); ++k) z += l0.weight()(j, k) * x(k, t);
      h[static_cast<size_t>(j)] = std::tanh(z);
    }
    for (int i = 0; i < l1.out_dim(); ++i) {
      double z = l1.bias()(i);
      for (int j = 0; j < l1.in_dim(); ++j) z += l1.weight()(i, j) * h[static_cast<size_t>(j)];
      y(i, t) = z;
    }
  }
  return y;
}

// Scalar log-density of a diagonal Gaussian at column t.
double LogProbByHand(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& log_std, const Eigen::MatrixXd& x,
                     Eigen::Index t) {
  double lp = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double s = std::exp(log_std(i, t));
    const double z = (x(i, t) - mean(i, t)) / s;
    lp += -0.5 * z * z - std::log(s) - 0.5 * kLog2Pi;
  }
  return lp;
}

struct Reference {
  PpoLossResult loss;
  std::vector<double> ratio;
  std::vector<bool> clipped_branch;  // the clipped branch of the min is selected with ratio outside the range
  std::vector<double> sq_error;
};

// The loss terms written out sample by sample with std::exp / std::log.
Reference EvaluateByHand(const nn::Mlp<double>& policy, const nn::Mlp<double>& value, const PpoBatch& b, const PpoLossConfig& c) {
  const Eigen::MatrixXd out = ForwardByHand(policy, b.observations);  // rows: mean, then log-std
  const Eigen::MatrixXd v = ForwardByHand(value, b.observations);
  Reference ref;
  const int n = static_cast<int>(b.observations.cols());
  int clipped = 0;
  for (int t = 0; t < n; ++t) {
    double logp = 0.0, kl = 0.0, ent = 0.0;
    for (int i = 0; i < kAct; ++i) {
      const double mu = out(i, t), ls = out(kAct + i, t), s = std::exp(ls);
      const double mu_o = b.old_mean(i, t), ls_o = b.old_log_std(i, t), s_o = std::exp(ls_o);
      const double z = (b.actions(i, t) - mu) / s;
      logp += -0.5 * z * z - ls - 0.5 * kLog2Pi;
      kl += std::log(s / s_o) + (s_o * s_o + (mu_o - mu) * (mu_o - mu)) / (2.0 * s * s) - 0.5;
      ent += 0.5 + 0.5 * kLog2Pi + std::log(s);
    }
    const double ratio = std::exp(logp - b.old_logp(t));
    const double a = b.advantages(t);
    const double r_clip = ratio < 1.0 - c.clip_param ? 1.0 - c.clip_param
                          : ratio > 1.0 + c.clip_param ? 1.0 + c.clip_param
                                                       : ratio;
    const double surr = std::min(ratio * a, r_clip * a);
    const double err = v(0, t) - b.returns(t);
    const double vl = std::min(err * err, c.vf_clip_param);
    if (std::abs(ratio - 1.0) > c.clip_param) ++clipped;
    ref.ratio.push_back(ratio);
    ref.clipped_branch.push_back(r_clip * a < ratio * a);
    ref.sq_error.push_back(err * err);
    ref.loss.surrogate += surr / n;
    ref.loss.kl += kl / n;
    ref.loss.entropy += ent / n;
    ref.loss.value_loss += vl / n;
    ref.loss.total += (-surr + c.kl_coeff * kl + c.vf_loss_coeff * vl - c.entropy_coeff * ent) / n;
  }
  ref.loss.clip_fraction = static_cast<double>(clipped) / n;
  return ref;
}

struct Problem {
  nn::Mlp<double> policy{{kObs, 5, 2 * kAct}, nn::Activation::kTanh};
  nn::Mlp<double> value{{kObs, 5, 1}, nn::Activation::kTanh};
  PpoBatch batch;
};

// A random problem: the old policy is the new one perturbed, actions drawn from the
// old policy, returns spread so that some squared value errors exceed vf_clip_param.
Problem MakeProblem(std::uint64_t seed) {
  Problem p;
  std::mt19937_64 rng(seed);
  p.policy.InitXavierUniform(rng, 1.0);
  p.value.InitXavierUniform(rng, 1.0);
  // Non-zero biases so every parameter is exercised.
  for (nn::Mlp<double>* net : {&p.policy, &p.value}) {
    for (int l = 0; l < net->num_layers(); ++l) {
      for (Eigen::Index i = 0; i < net->layer(l).bias().size(); ++i) net->layer(l).bias()(i) = 0.3 * nn::StandardNormal(rng);
    }
  }
  PpoBatch& b = p.batch;
  b.observations.resize(kObs, kN);
  for (Eigen::Index k = 0; k < b.observations.size(); ++k) b.observations(k) = nn::StandardNormal(rng);
  const Eigen::MatrixXd out = ForwardByHand(p.policy, b.observations);
  const Eigen::MatrixXd v = ForwardByHand(p.value, b.observations);
  b.old_mean.resize(kAct, kN);
  b.old_log_std.resize(kAct, kN);
  b.actions.resize(kAct, kN);
  b.old_logp.resize(kN);
  b.advantages.resize(kN);
  b.returns.resize(kN);
  for (int t = 0; t < kN; ++t) {
    for (int i = 0; i < kAct; ++i) {
      b.old_mean(i, t) = out(i, t) + 0.3 * nn::StandardNormal(rng);
      b.old_log_std(i, t) = out(kAct + i, t) + 0.2 * nn::StandardNormal(rng);
      b.actions(i, t) = b.old_mean(i, t) + std::exp(b.old_log_std(i, t)) * nn::StandardNormal(rng);
    }
    b.old_logp(t) = LogProbByHand(b.old_mean, b.old_log_std, b.actions, t);
    b.advantages(t) = nn::StandardNormal(rng);
    b.returns(t) = v(0, t) + 1.2 * nn::StandardNormal(rng);
  }
  return p;
}

const PpoLossConfig kConfig{.clip_param = 0.2, .vf_clip_param = 1.0, .kl_coeff = 0.3, .vf_loss_coeff = 0.7,
                            .entropy_coeff = 0.05};

// True if every sample is at least `margin` away from every kink of the loss and
// both branches of both the ratio min/clip and the value clip occur.
bool WellSeparated(const Reference& ref, const PpoBatch& b, const PpoLossConfig& c, double margin) {
  bool any_clipped = false, any_unclipped = false, any_capped = false, any_uncapped = false;
  for (int t = 0; t < kN; ++t) {
    if (std::abs(ref.ratio[static_cast<size_t>(t)] - (1.0 - c.clip_param)) < margin) return false;
    if (std::abs(ref.ratio[static_cast<size_t>(t)] - (1.0 + c.clip_param)) < margin) return false;
    if (std::abs(b.advantages(t)) < margin) return false;
    if (std::abs(ref.sq_error[static_cast<size_t>(t)] - c.vf_clip_param) < margin) return false;
    (ref.clipped_branch[static_cast<size_t>(t)] ? any_clipped : any_unclipped) = true;
    (ref.sq_error[static_cast<size_t>(t)] > c.vf_clip_param ? any_capped : any_uncapped) = true;
  }
  return any_clipped && any_unclipped && any_capped && any_uncapped;
}

Problem MakeSeparatedProblem() {
  for (std::uint64_t seed = 1; seed < 1000; ++seed) {
    Problem p = MakeProblem(seed);
    if (WellSeparated(EvaluateByHand(p.policy, p.value, p.batch, kConfig), p.batch, kConfig, 1e-3)) return p;
  }
  throw std::runtime_error("no well-separated problem found");
}

TEST_CASE("PPO loss terms match a sample-by-sample evaluation") {
  Problem p = MakeSeparatedProblem();
  const Reference ref = EvaluateByHand(p.policy, p.value, p.batch, kConfig);
  const PpoLossResult r = ComputePpoLoss(p.policy, p.value, p.batch, kConfig);
  CHECK(r.total == Approx(ref.loss.total).margin(1e-12));
  CHECK(r.surrogate == Approx(ref.loss.surrogate).margin(1e-12));
  CHECK(r.kl == Approx(ref.loss.kl).margin(1e-12));
  CHECK(r.entropy == Approx(ref.loss.entropy).margin(1e-12));
  CHECK(r.value_loss == Approx(ref.loss.value_loss).margin(1e-12));
  CHECK(r.clip_fraction == Approx(ref.loss.clip_fraction).margin(1e-15));
  CHECK(r.clip_fraction > 0.0);
  CHECK(r.clip_fraction < 1.0);
  CHECK(r.kl > 0.0);
}

TEST_CASE("PPO loss gradient of every parameter matches central differences") {
  Problem p = MakeSeparatedProblem();
  const Reference ref = EvaluateByHand(p.policy, p.value, p.batch, kConfig);
  const auto clipped = std::count(ref.clipped_branch.begin(), ref.clipped_branch.end(), true);
  const auto capped = std::count_if(ref.sq_error.begin(), ref.sq_error.end(), [](double e) { return e > kConfig.vf_clip_param; });
  WARN(clipped << " of " << kN << " samples on the clipped surrogate branch, " << capped << " with a capped value loss");
  ComputePpoLoss(p.policy, p.value, p.batch, kConfig);
  Eigen::VectorXd g_pi, g_v, theta_pi, theta_v;
  p.policy.GetGradients(&g_pi);
  p.value.GetGradients(&g_v);
  p.policy.GetParameters(&theta_pi);
  p.value.GetParameters(&theta_v);

  // A second call must give the same gradients (ComputePpoLoss zeroes them first).
  ComputePpoLoss(p.policy, p.value, p.batch, kConfig);
  Eigen::VectorXd g_again;
  p.policy.GetGradients(&g_again);
  CHECK((g_again - g_pi).cwiseAbs().maxCoeff() == 0.0);

  const double h = 1e-6;
  double max_rel = 0.0;
  int checked = 0, zero_grads = 0;
  for (nn::Mlp<double>* net : {&p.policy, &p.value}) {
    const bool is_policy = net == &p.policy;
    const Eigen::VectorXd& theta = is_policy ? theta_pi : theta_v;
    const Eigen::VectorXd& g = is_policy ? g_pi : g_v;
    for (Eigen::Index k = 0; k < theta.size(); ++k) {
      Eigen::VectorXd shifted = theta;
      shifted(k) = theta(k) + h;
      net->SetParameters(shifted);
      const double up = ComputePpoLoss(p.policy, p.value, p.batch, kConfig).total;
      shifted(k) = theta(k) - h;
      net->SetParameters(shifted);
      const double down = ComputePpoLoss(p.policy, p.value, p.batch, kConfig).total;
      net->SetParameters(theta);
      const double fd = (up - down) / (2.0 * h);
      const double scale = std::max({std::abs(fd), std::abs(g(k)), 1e-8});
      const double rel = std::abs(fd - g(k)) / scale;
      if (g(k) == 0.0) ++zero_grads;
      max_rel = std::max(max_rel, rel);
      ++checked;
      INFO((is_policy ? "policy" : "value") << " parameter " << k << ": analytic " << g(k) << ", fd " << fd);
      CHECK(rel < 1e-5);
    }
  }
  CHECK(checked == p.policy.num_parameters() + p.value.num_parameters());
  CHECK(zero_grads == 0);
  WARN("max relative gradient error over " << checked << " parameters: " << max_rel);
}

TEST_CASE("PPO loss with the new policy equal to the old one") {
  Problem p = MakeProblem(3);
  // Make the batch's old policy the current one.
  const Eigen::MatrixXd out = ForwardByHand(p.policy, p.batch.observations);
  p.batch.old_mean = out.topRows(kAct);
  p.batch.old_log_std = out.bottomRows(kAct);
  for (int t = 0; t < kN; ++t) p.batch.old_logp(t) = LogProbByHand(p.batch.old_mean, p.batch.old_log_std, p.batch.actions, t);
  const PpoLossResult r = ComputePpoLoss(p.policy, p.value, p.batch, kConfig);
  const Reference ref = EvaluateByHand(p.policy, p.value, p.batch, kConfig);
  for (double ratio : ref.ratio) CHECK(ratio == Approx(1.0).margin(1e-12));
  CHECK(r.kl == Approx(0.0).margin(1e-12));
  CHECK(r.surrogate == Approx(p.batch.advantages.mean()).margin(1e-12));
  CHECK(r.clip_fraction == 0.0);
  CHECK(r.total == Approx(ref.loss.total).margin(1e-12));
}

TEST_CASE("PPO loss rejects bad shapes and coefficients") {
  Problem p = MakeProblem(1);
  PpoBatch bad = p.batch;
  bad.advantages.resize(kN - 1);
  CHECK_THROWS_AS(ComputePpoLoss(p.policy, p.value, bad, kConfig), std::invalid_argument);
  bad = p.batch;
  bad.old_log_std.resize(kAct, 1);
  CHECK_THROWS_AS(ComputePpoLoss(p.policy, p.value, bad, kConfig), std::invalid_argument);
  nn::Mlp<double> wrong_policy({kObs, 5, kAct}, nn::Activation::kTanh);
  CHECK_THROWS_AS(ComputePpoLoss(wrong_policy, p.value, p.batch, kConfig), std::invalid_argument);
  PpoLossConfig c = kConfig;
  c.vf_clip_param = 0.0;
  CHECK_THROWS_AS(ComputePpoLoss(p.policy, p.value, p.batch, c), std::invalid_argument);
  c = kConfig;
  c.clip_param = -0.1;
  CHECK_THROWS_AS(ComputePpoLoss(p.policy, p.value, p.batch, c), std::invalid_argument);
}

}  // namespace
}  // namespace safedock::rl
