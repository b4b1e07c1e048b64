// Data-parallel collection: processes (played by threads) that each step a contiguous
// share of the environments return exactly the rollout of one collector over all of
// them; the exchange format and the shares are checked on their own.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/pendulum/pendulum_environment.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/process_group.h"
#include "safedock/learning/rl/rollout_bytes.h"
#include "safedock/learning/rl/rollout_collector.h"
#include "safedock/learning/rl/sharded_rollout_collector.h"
#include "tests/support/thread_process_group.h"

namespace safedock::rl {
namespace {

using testing::ThreadExchange;
using testing::ThreadProcessGroup;

ActorCritic SmallModel() {
  std::mt19937_64 rng(3);
  return ActorCritic(3, 1, ActorCriticConfig{.hidden = {16, 16}}, rng);
}

// Bit-for-bit equality of two doubles' representations (NaN payloads included).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void RequireSameRollout(const Rollout& a, const Rollout& b) {
  REQUIRE(a.size() == b.size());
  CHECK(a.batch.observations == b.batch.observations);
  CHECK(a.batch.actions == b.batch.actions);
  CHECK(a.batch.old_logp == b.batch.old_logp);
  CHECK(a.batch.old_mean == b.batch.old_mean);
  CHECK(a.batch.old_log_std == b.batch.old_log_std);
  CHECK(a.raw_observations == b.raw_observations);
  REQUIRE(a.transitions.size() == b.transitions.size());
  for (std::size_t j = 0; j < a.transitions.size(); ++j) {
    INFO("sample " << j);
    REQUIRE(SameBits(a.transitions[j].reward, b.transitions[j].reward));
    REQUIRE(SameBits(a.transitions[j].value, b.transitions[j].value));
    REQUIRE(SameBits(a.transitions[j].next_value, b.transitions[j].next_value));
    REQUIRE(a.transitions[j].terminated == b.transitions[j].terminated);
    REQUIRE(a.transitions[j].truncated == b.transitions[j].truncated);
  }
  REQUIRE(a.episodes.size() == b.episodes.size());
  for (std::size_t e = 0; e < a.episodes.size(); ++e) {
    INFO("episode " << e);
    CHECK(a.episodes[e].seed == b.episodes[e].seed);
    CHECK(SameBits(a.episodes[e].episode_return, b.episodes[e].episode_return));
    CHECK(a.episodes[e].length == b.episodes[e].length);
    CHECK(a.episodes[e].environment == b.episodes[e].environment);
    CHECK(a.episodes[e].end_step == b.episodes[e].end_step);
  }
}

TEST_CASE("ContiguousShare: the ranks cover every item once, in order, shares within one of each other") {
  for (int n = 0; n <= 23; ++n) {
    for (int size = 1; size <= 9; ++size) {
      int next = 0, smallest = n, largest = 0;
      for (int rank = 0; rank < size; ++rank) {
        const IndexRange r = ContiguousShare(n, rank, size);
        REQUIRE(r.begin == next);
        REQUIRE(r.size() >= 0);
        next = r.end;
        smallest = std::min(smallest, r.size());
        largest = std::max(largest, r.size());
      }
      CHECK(next == n);
      CHECK(largest - smallest <= 1);
    }
  }
  CHECK_THROWS_AS(ContiguousShare(5, 2, 2), std::invalid_argument);
  CHECK_THROWS_AS(ContiguousShare(-1, 0, 1), std::invalid_argument);
}

TEST_CASE("Rollouts and episode records survive the exchange format bit for bit, and bad bytes are refused") {
  auto diagram = PendulumEnvironment::MakeDiagram();
  VectorEnvironment envs([&](int) { return std::make_unique<PendulumEnvironment>(diagram); }, 3, 1);
  VectorRolloutCollector collector(envs, 210, 5);
  ActorCritic model = SmallModel();
  Rollout r;
  collector.Collect(model, 2, &r);
  r.batch.advantages.setLinSpaced(r.size(), -1.0, 1.0);
  r.batch.returns.setConstant(-0.0);
  r.transitions[7].reward = std::numeric_limits<double>::quiet_NaN();
  r.episodes.front().metrics = {{"max_e1", 0.25}, {"violated", 1.0}};
  const std::string bytes = EncodeRollout(r);
  const Rollout back = DecodeRollout(bytes);
  RequireSameRollout(r, back);
  CHECK(back.batch.advantages == r.batch.advantages);
  CHECK(std::signbit(back.batch.returns[0]));
  CHECK(back.episodes.front().metrics == r.episodes.front().metrics);
  CHECK(EncodeRollout(back) == bytes);
  const std::vector<EpisodeRecord> records = DecodeEpisodeRecords(EncodeEpisodeRecords(r.episodes));
  REQUIRE(records.size() == r.episodes.size());
  CHECK(records.front().metrics == r.episodes.front().metrics);
  CHECK_THROWS_WITH(DecodeRollout(bytes.substr(0, bytes.size() - 3)), Catch::Contains("DecodeRollout: truncated"));
  CHECK_THROWS_WITH(DecodeRollout(bytes + "x"), Catch::Contains("trailing bytes"));
  CHECK_THROWS_WITH(DecodeRollout(EncodeEpisodeRecords(r.episodes)), Catch::Contains("wrong tag"));
}

// Collects iteration `iteration` on `ranks` threads, each over its contiguous share of
// `n` environments; returns every rank's merged rollout.
std::vector<Rollout> CollectSharded(int n, int ranks, int steps, std::uint64_t iteration) {
  auto diagram = PendulumEnvironment::MakeDiagram();
  auto exchange = std::make_shared<ThreadExchange>(ranks);
  std::vector<Rollout> out(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int rank = 0; rank < ranks; ++rank) {
    threads.emplace_back([&, rank] {
      const IndexRange share = ContiguousShare(n, rank, ranks);
      VectorEnvironment envs([&](int) { return std::make_unique<PendulumEnvironment>(diagram); }, share.size(), 1);
      VectorRolloutCollector local(envs, steps, 9, true, share.begin);
      ThreadProcessGroup group(exchange, rank);
      ShardedRolloutCollector collector(local, group);
      ActorCritic model = SmallModel();
      collector.Collect(model, iteration, &out[static_cast<std::size_t>(rank)]);
    });
  }
  for (auto& t : threads) t.join();
  return out;
}

TEST_CASE("ShardedRolloutCollector on 2, 3 and 7 processes returns one collector's rollout over all environments") {
  constexpr int kEnvironments = 7, kSteps = 450;  // two whole 200-step episodes, then a cut one
  auto diagram = PendulumEnvironment::MakeDiagram();
  VectorEnvironment all([&](int) { return std::make_unique<PendulumEnvironment>(diagram); }, kEnvironments, 2);
  VectorRolloutCollector one(all, kSteps, 9);
  ActorCritic model = SmallModel();
  Rollout reference;
  one.Collect(model, 3, &reference);
  REQUIRE(reference.episodes.size() == 2 * kEnvironments);
  // One collector lists episodes by the step they ended, then by environment.
  CHECK(reference.episodes[0].environment == 0);
  CHECK(reference.episodes[1].environment == 1);
  CHECK(reference.episodes[kEnvironments].end_step == 399);
  for (const int ranks : {2, 3, 7}) {
    INFO(ranks << " processes");
    const std::vector<Rollout> rollouts = CollectSharded(kEnvironments, ranks, kSteps, 3);
    for (const Rollout& r : rollouts) RequireSameRollout(reference, r);
  }
}

TEST_CASE("Mlp::Infer: a column's output depends on that column alone, and agrees with Forward to float rounding") {
  std::mt19937_64 rng(17);
  nn::Mlp<float> net({5, 40, 40, 3}, nn::Activation::kTanh);
  net.InitOrthogonal(rng, std::sqrt(2.0), 1.0);
  std::normal_distribution<float> normal;
  nn::Mlp<float>::Matrix x(5, 21);
  for (Eigen::Index k = 0; k < x.size(); ++k) x.data()[k] = normal(rng);
  nn::Mlp<float>::InferenceWorkspace w;
  nn::Mlp<float>::Matrix whole, part, alone;
  net.Infer(x, &w, &whole);
  const nn::Mlp<float>::Matrix forward = net.Forward(x);
  CHECK((whole - forward).cwiseAbs().maxCoeff() <= 1e-5f * (1.0f + forward.cwiseAbs().maxCoeff()));
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    net.Infer(x.col(j), &w, &alone);
    REQUIRE(alone.col(0) == whole.col(j));  // bit for bit: alone, in the batch, anywhere
  }
  for (const Eigen::Index begin : {1, 3, 9}) {
    net.Infer(x.middleCols(begin, 11), &w, &part);
    REQUIRE(part == whole.middleCols(begin, 11));
  }
  CHECK_THROWS_AS(net.Infer(x.topRows(4), &w, &part), std::invalid_argument);
}

}  // namespace
}  // namespace safedock::rl
