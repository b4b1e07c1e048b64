// EncodeEpisodeResults / DecodeEpisodeResults (diagrams/docking/episode_result_bytes.h), the bytes
// MPI ranks exchange in a distributed `safedock verify`, and MpiSession's one-process
// fallback with the distributed runner over it.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "apps/distributed_verification.h"
#include "safedock/diagrams/docking/episode_result_bytes.h"
#include "apps/mpi_session.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/docking_verification.h"

namespace {

using safedock::DockingEpisodeResult;
using safedock::DecodeEpisodeResults;
using safedock::EncodeEpisodeResults;

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

std::vector<std::uint64_t> Bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> b;
  for (double x : v) b.push_back(Bits(x));
  return b;
}

// Every field of `a` equals `b`'s, doubles bit for bit.
void RequireIdentical(const DockingEpisodeResult& a, const DockingEpisodeResult& b) {
  CHECK(a.seed == b.seed);
  CHECK(Bits(a.end_time) == Bits(b.end_time));
  CHECK(a.violated == b.violated);
  CHECK(Bits(a.violation_time) == Bits(b.violation_time));
  CHECK(a.violation_which == b.violation_which);
  CHECK(Bits(a.violation_value) == Bits(b.violation_value));
  CHECK(a.violation_component == b.violation_component);
  CHECK(a.violation_message == b.violation_message);
  CHECK(a.violation_source == b.violation_source);
  CHECK(a.violation_measured == b.violation_measured);
  CHECK(a.violation_singular == b.violation_singular);
  CHECK(Bits(a.max_e1_norm) == Bits(b.max_e1_norm));
  CHECK(Bits(a.max_e2_norm) == Bits(b.max_e2_norm));
  CHECK(a.filter == b.filter);
  CHECK(Bits(a.intervention_cost) == Bits(b.intervention_cost));
  CHECK(Bits(a.peak_correction) == Bits(b.peak_correction));
  CHECK(Bits(a.onsets) == Bits(b.onsets));
  CHECK(Bits(a.releases) == Bits(b.releases));
  CHECK(Bits(a.active_time_fraction) == Bits(b.active_time_fraction));
  CHECK(Bits(a.episode_return) == Bits(b.episode_return));
  CHECK(a.policy_steps == b.policy_steps);
  CHECK(a.steps == b.steps);
  CHECK(a.derivative_evaluations == b.derivative_evaluations);
  CHECK(Bits(a.wall_time_s) == Bits(b.wall_time_s));
  REQUIRE(a.log.size() == b.log.size());
  REQUIRE(a.log.num_samples() == b.log.num_samples());
  CHECK(Bits(a.log.times()) == Bits(b.log.times()));
  for (int i = 0; i < a.log.num_samples(); ++i) {
    for (int j = 0; j < a.log.size(); ++j) CHECK(Bits(a.log.value(i)[j]) == Bits(b.log.value(i)[j]));
  }
}

// A result with every field away from its default, and awkward values.
DockingEpisodeResult Unusual() {
  DockingEpisodeResult r;
  r.seed = std::numeric_limits<std::uint64_t>::max();
  r.end_time = 12.345678901234567;
  r.violated = true;
  r.violation_time = -0.0;
  r.violation_which = "e2";
  r.violation_value = std::bit_cast<double>(std::uint64_t{0x7ff8000000000123});  // a NaN with a payload
  r.violation_component = 8;
  r.violation_message = std::string("terminated at t = 1 s by 'loop/x'\n\0 |e1| = 1 \xc3\xa9", 45);
  r.violation_source = "loop/funnel_monitor";
  r.violation_measured = true;
  r.violation_singular = true;
  r.max_e1_norm = std::numeric_limits<double>::denorm_min();
  r.max_e2_norm = std::numeric_limits<double>::infinity();
  r.filter = "dwell_time_funnel";
  r.intervention_cost = -std::numeric_limits<double>::infinity();
  r.peak_correction = 1e308;
  r.onsets = {0.1, 0.2, 1.0 / 3.0};
  r.releases = {0.15};
  r.active_time_fraction = 0.1 + 0.2;
  r.episode_return = -123.456;
  r.policy_steps = 60;
  r.steps = 1L << 40;
  r.derivative_evaluations = -1;
  r.wall_time_s = 0.001;
  r.log = safedock::VectorLog(3);
  r.log.Add(0.0, Eigen::Vector3d(1.0, -0.0, std::nan("")));
  r.log.Add(0.5, Eigen::Vector3d(2.0, 3.0, 4.0));
  return r;
}

TEST_CASE("episode results survive the bytes bit for bit") {
  const std::vector<DockingEpisodeResult> results = {Unusual(), DockingEpisodeResult(), Unusual()};
  const std::vector<DockingEpisodeResult> back = DecodeEpisodeResults(EncodeEpisodeResults(results));
  REQUIRE(back.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) RequireIdentical(back[k], results[k]);
  CHECK(DecodeEpisodeResults(EncodeEpisodeResults({})).empty());
}

TEST_CASE("a real verification episode's result survives the bytes") {
  safedock::VerificationOptions options;
  options.episodes = 1;
  const auto episode = safedock::MakeVerificationEpisode(safedock::StressClass::kNoise, 0, {}, options);
  const DockingEpisodeResult r = safedock::RunVerificationEpisode(episode);
  const auto back = DecodeEpisodeResults(EncodeEpisodeResults({r}));
  REQUIRE(back.size() == 1);
  RequireIdentical(back[0], r);
}

TEST_CASE("bytes that EncodeEpisodeResults did not write are refused") {
  const std::string bytes = EncodeEpisodeResults({Unusual()});
  CHECK_THROWS_WITH(DecodeEpisodeResults(bytes.substr(0, bytes.size() - 1)), Catch::Contains("truncated"));
  CHECK_THROWS_WITH(DecodeEpisodeResults(bytes + "x"), Catch::Contains("trailing"));
  CHECK_THROWS_WITH(DecodeEpisodeResults("not results at all"), Catch::Contains("wrong tag"));
  CHECK_THROWS_AS(DecodeEpisodeResults(""), std::invalid_argument);
}

TEST_CASE("RankShare deals indices round robin, each exactly once") {
  using safedock::apps::RankShare;
  CHECK(RankShare(7, 0, 3) == std::vector<int>{0, 3, 6});
  CHECK(RankShare(7, 2, 3) == std::vector<int>{2, 5});
  CHECK(RankShare(2, 3, 4).empty());  // more ranks than items: this one idles
  CHECK(RankShare(5, 0, 1) == std::vector<int>{0, 1, 2, 3, 4});
  CHECK_THROWS_AS(RankShare(5, 1, 1), std::invalid_argument);
}

// This test compiles apps/mpi_session.cc without SAFEDOCK_WITH_MPI: the fallback.
TEST_CASE("without MPI a session is rank 0 of 1 and the distributed runner runs everything here") {
  int argc = 0;
  char** argv = nullptr;
  const safedock::apps::MpiSession session(&argc, &argv);
  CHECK(session.rank() == 0);
  CHECK(session.size() == 1);
  CHECK(session.AllGather("abc") == std::vector<std::string>{"abc"});
  CHECK(session.Broadcast("xyz") == "xyz");
  safedock::VerificationOptions options;
  std::vector<safedock::VerificationEpisode> batch;
  for (int k = 0; k < 3; ++k) {
    batch.push_back(safedock::MakeVerificationEpisode(safedock::StressClass::kRandom, k, {}, options));
  }
  safedock::ThreadPool pool(2);
  const auto expected = safedock::RunVerificationBatch(batch, pool);
  const auto results = safedock::apps::MakeDistributedBatchRunner(session, pool)(batch);
  REQUIRE(results.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(results[k].seed == expected[k].seed);
    CHECK(Bits(results[k].max_e2_norm) == Bits(expected[k].max_e2_norm));
    CHECK(Bits(results[k].episode_return) == Bits(expected[k].episode_return));
  }
}

}  // namespace
