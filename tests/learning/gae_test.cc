#include "safedock/learning/rl/gae.h"

#include <random>

#include <catch2/catch.hpp>

namespace safedock::rl {
namespace {

TEST_CASE("GAE on a hand-computed batch: one episode terminates, the next is truncated") {
  // gamma 0.9, lambda 0.5; by hand (gamma lambda = 0.45):
  //   t2: delta = 2 - 0.2 = 1.8 (terminal)               A = 1.8
  //   t1: delta = 0 + 0.9 * 0.2 - 0.6 = -0.42            A = -0.42 + 0.45 * 1.8 = 0.39
  //   t0: delta = 1 + 0.9 * 0.6 - 0.5 = 1.04             A = 1.04 + 0.45 * 0.39 = 1.2155
  //   t4: delta = 0.5 + 0.9 * 1.0 - 0.4 = 1.0 (truncated) A = 1.0
  //   t3: delta = -1 + 0.9 * 0.4 - 0.3 = -0.94           A = -0.94 + 0.45 * 1.0 = -0.49
  const std::vector<Transition> batch = {
      {1.0, 0.5, 0.6, false, false}, {0.0, 0.6, 0.2, false, false}, {2.0, 0.2, 99.0, true, false},
      {-1.0, 0.3, 0.4, false, false}, {0.5, 0.4, 1.0, false, true}};
  const GaeResult r = ComputeGae(batch, 0.9, 0.5);
  const double a[] = {1.2155, 0.39, 1.8, -0.49, 1.0};
  for (int t = 0; t < 5; ++t) {
    CHECK(r.advantages[t] == Approx(a[t]).margin(1e-12));
    CHECK(r.returns[t] == Approx(a[t] + batch[t].value).margin(1e-12));
  }
}

// Independent forms: lambda = 1 gives the discounted return (bootstrapped at a
// truncation) minus V; lambda = 0 gives the one-step TD error.
TEST_CASE("GAE reduces to Monte Carlo returns at lambda 1 and to TD errors at lambda 0") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Transition> batch;
  for (int episode = 0; episode < 4; ++episode) {
    const int length = 3 + episode;
    for (int t = 0; t < length; ++t) {
      Transition x{u(rng), u(rng), u(rng), false, false};
      if (t + 1 == length) (episode % 2 ? x.truncated : x.terminated) = true;
      // Within an episode s_{t+1} is the next transition's state: one critic value.
      if (t > 0) batch.back().next_value = x.value;
      batch.push_back(x);
    }
  }
  const double gamma = 0.95;
  const GaeResult mc = ComputeGae(batch, gamma, 1.0);
  const GaeResult td = ComputeGae(batch, gamma, 0.0);
  for (size_t t = 0; t < batch.size(); ++t) {
    double ret = 0.0, discount = 1.0;
    size_t k = t;
    for (;; ++k) {
      ret += discount * batch[k].reward;
      discount *= gamma;
      if (batch[k].terminated) break;
      if (batch[k].truncated) {
        ret += discount * batch[k].next_value;
        break;
      }
    }
    CHECK(mc.advantages[t] == Approx(ret - batch[t].value).margin(1e-12));
    const double bootstrap = batch[t].terminated ? 0.0 : batch[t].next_value;
    CHECK(td.advantages[t] == Approx(batch[t].reward + gamma * bootstrap - batch[t].value).margin(1e-12));
  }
}

TEST_CASE("GAE refuses bad coefficients and an unfinished batch") {
  const std::vector<Transition> open = {{1.0, 0.0, 0.0, false, false}};
  CHECK_THROWS_WITH(ComputeGae(open, 0.9, 0.5), Catch::Contains("neither terminates nor is truncated"));
  CHECK_THROWS_WITH(ComputeGae({}, 1.5, 0.5), Catch::Contains("gamma"));
  CHECK_THROWS_WITH(ComputeGae({}, 0.9, -0.1), Catch::Contains("lambda"));
}

}  // namespace
}  // namespace safedock::rl
