#include "safedock/systems/control/sampled_policy.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock {
namespace {

using Catch::Contains;

// Outputs the context's time: y = t (s).
class Clock final : public LeafSystem {
 public:
  Clock() : LeafSystem("clock") {
    DeclareVectorOutputPort(
        "t", 1, [](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y[0] = c.get_time(); },
        OutputDependencies::None());
  }
};

// Acts with its observation and records every observation it was given.
class EchoPolicy final : public Policy {
 public:
  int observation_size() const override { return 1; }
  int action_size() const override { return 1; }
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64&,
           Eigen::Ref<Eigen::VectorXd> action) const override {
    action = observation;
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(observation[0]);
  }
  std::vector<double> seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<double> seen_;
};

double Clip(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

TEST_CASE("SampledPolicy: samples at exactly t_k = k period, holds the clipped action in between") {
  const double period = 0.3, lower = 0.2, upper = 1.0, t_end = 2.0;
  for (IntegratorScheme scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                                    IntegratorScheme::kDopri5}) {
    INFO(to_string(scheme));
    auto echo = std::make_shared<EchoPolicy>();
    DiagramBuilder b("sampled");
    auto* clock = b.AddSystem<Clock>();
    auto* sp = b.AddSystem<SampledPolicy>(echo, period, Eigen::VectorXd::Constant(1, lower),
                                          Eigen::VectorXd::Constant(1, upper));
    b.Connect(*clock, *sp);
    b.ExportOutput(sp->get_action_output_port(), "action");
    auto d = b.Build();
    CHECK_FALSE(sp->HasDirectFeedthrough(0, 0));
    SimulatorConfig config;
    config.integrator = scheme;
    config.fixed_step = 0.07;  // steps that do not divide the period
    Simulator sim(*d, nullptr, config);
    std::vector<std::pair<double, double>> samples;  // (t, action) after every step
    sim.set_monitor([&](const Context& c) { samples.emplace_back(c.get_time(), d->get_output_port(0).Eval(c)[0]); });
    for (double t = 0.05; t < t_end; t += 0.1) {  // also between steps, off the sample times
      sim.AdvanceTo(t);
      const double t_k = period * std::floor(t / period);
      CHECK(d->get_output_port(0).Eval(sim.get_context())[0] == Clip(t_k, lower, upper));
    }
    sim.AdvanceTo(t_end);
    // The policy was called at exactly t_k = k * period, k = 0..6, and only then.
    const std::vector<double> seen = echo->seen();
    REQUIRE(seen.size() == 7);
    for (size_t k = 0; k < seen.size(); ++k) CHECK(seen[k] == static_cast<double>(k) * period);
    // Between samples the action is the clipped a_k; at t_k itself the monitor runs
    // before t_k's event, so it may still show a_{k-1}.
    for (const auto& [t, a] : samples) {
      double k = std::floor(t / period);  // the last sample time t_k <= t, exactly
      if (k * period > t) k -= 1;
      if ((k + 1) * period <= t) k += 1;
      const double t_k = k * period;
      INFO("t = " << t);
      if (t == t_k) {
        // Before the first sample the held action is the initial zero.
        const double previous = k == 0 ? 0.0 : Clip((k - 1) * period, lower, upper);
        CHECK((a == Clip(t_k, lower, upper) || a == previous));
      } else {
        CHECK(a == Clip(t_k, lower, upper));
      }
    }
  }
}

// The actions a_0 .. a_{n-1} of a stand-alone block on a fixed observation,
// read in the middle of each period; the context reseeded with `seed` unless 0.
std::vector<Eigen::VectorXd> Actions(const SampledPolicy& sp, std::uint64_t seed, int n) {
  auto context = sp.CreateDefaultContext();
  sp.get_observation_input_port().FixValue(context.get(), Eigen::VectorXd::Zero(sp.policy().observation_size()));
  if (seed != 0) sp.SetSeed(context.get(), seed);
  Simulator sim(sp, std::move(context));
  std::vector<Eigen::VectorXd> actions;
  for (int k = 0; k < n; ++k) {
    sim.AdvanceTo((k + 0.5) * sp.period());
    actions.push_back(sp.get_action_output_port().Eval(sim.get_context()));
  }
  return actions;
}

TEST_CASE("SampledPolicy: the seed's bounds") {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  REQUIRE(lower.size() == 9);
  REQUIRE(upper.size() == 9);
  for (int i = 0; i < 6; ++i) {
    CHECK(lower[i] == -0.75);
    CHECK(upper[i] == 0.75);
  }
  for (int i = 6; i < 9; ++i) {
    CHECK(lower[i] == -0.15);
    CHECK(upper[i] == 0.15);
  }
}

TEST_CASE("SampledPolicy with a uniform random policy: in the bounds, new each period, reproducible by seed") {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  // The policy's box is wider than the clipping bounds in the last three elements.
  Eigen::VectorXd wide_lower = lower, wide_upper = upper;
  wide_lower.tail(3).setConstant(-0.5);
  wide_upper.tail(3).setConstant(0.5);
  auto policy = std::make_shared<UniformRandomPolicy>(12, wide_lower, wide_upper);
  const SampledPolicy sp(policy, 1.0, lower, upper, 123);
  const int n = 40;
  const std::vector<Eigen::VectorXd> a = Actions(sp, 0, n);
  int clipped = 0;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 9; ++i) {
      CHECK(a[k][i] >= lower[i]);
      CHECK(a[k][i] <= upper[i]);
      if (i >= 6 && std::abs(a[k][i]) == 0.15) ++clipped;
    }
    // Every unclipped element changes (clipped ones may sit at the same bound).
    if (k > 0) CHECK((a[k] - a[k - 1]).head(6).cwiseAbs().minCoeff() > 0.0);
  }
  // P(|U(-0.5, 0.5)| > 0.15) = 0.7 per element: about 84 of 120 are clipped.
  CHECK(clipped > 50);
  CHECK(clipped < 115);
  // The same seed gives the same sequence, by constructor or by SetSeed; other seeds differ.
  CHECK(Actions(sp, 0, n) == a);
  CHECK(Actions(sp, 123, n) == a);
  const SampledPolicy sp7(policy, 1.0, lower, upper, 7);
  const std::vector<Eigen::VectorXd> b = Actions(sp, 7, n);
  CHECK(Actions(sp7, 0, n) == b);
  for (int k = 0; k < n; ++k) CHECK(a[k] != b[k]);
  // SetSeed changes the context's generator to a freshly seeded one.
  auto context = sp.CreateDefaultContext();
  sp.SetSeed(context.get(), 99);
  CHECK(sp.get_generator(*context) == std::mt19937_64(99));
}

TEST_CASE("SampledPolicy: a cloned context continues with the same generator") {
  auto policy = std::make_shared<UniformRandomPolicy>(1, Eigen::VectorXd::Constant(2, -1.0),
                                                      Eigen::VectorXd::Constant(2, 1.0));
  const SampledPolicy sp(policy, 0.5, Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Constant(2, 1.0), 5);
  auto context = sp.CreateDefaultContext();
  sp.get_observation_input_port().FixValue(context.get(), Eigen::VectorXd::Zero(1));
  Simulator first(sp, std::move(context));
  first.AdvanceTo(1.2);  // samples at 0, 0.5, 1
  Simulator second(sp, first.get_context().Clone());
  first.AdvanceTo(3.2);
  second.AdvanceTo(3.2);
  CHECK(sp.get_action_output_port().Eval(first.get_context()) ==
        sp.get_action_output_port().Eval(second.get_context()));
}

TEST_CASE("SampledPolicy with the zero policy holds zeros") {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  const SampledPolicy sp(std::make_shared<ZeroPolicy>(5, 9), 1.0, lower, upper);
  for (const Eigen::VectorXd& a : Actions(sp, 3, 5)) CHECK(a == Eigen::VectorXd::Zero(9));
}

TEST_CASE("SampledPolicy rejects a null policy, mismatched or crossed bounds and a bad period") {
  auto policy = std::make_shared<ZeroPolicy>(1, 2);
  const Eigen::Vector2d lo(-1, -1), hi(1, 1);
  CHECK_THROWS_WITH(SampledPolicy(nullptr, 1.0, lo, hi), Contains("null"));
  CHECK_THROWS_WITH(SampledPolicy(policy, 1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()),
                    Contains("action size is 2"));
  CHECK_THROWS_WITH(SampledPolicy(policy, 1.0, hi, lo), Contains("at i = 0"));
  CHECK_THROWS_WITH(SampledPolicy(policy, 0.0, lo, hi), Contains("period > 0"));
  CHECK_THROWS_WITH(SampledPolicy(policy, 1.0, lo, hi, 0, -1.0), Contains("offset >= 0"));
}

}  // namespace
}  // namespace safedock
