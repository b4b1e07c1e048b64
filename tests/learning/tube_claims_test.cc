// CheckTubeClaims: each verdict on series built to land on either side of its rule.
#include "safedock/learning/docking/tube_claims.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace safedock::rl {
namespace {

TubeSeries Clean(int n) {
  TubeSeries s;
  for (int i = 0; i < n; ++i) s.mean_return.push_back(-30.0 + 0.1 * i);  // improving
  s.training_collisions.assign(static_cast<std::size_t>(n), 0.0);
  s.evaluation_collisions.assign(3, 0.0);
  return s;
}

TEST_CASE("CheckTubeClaims: no collision holds, and one colliding episode anywhere refutes it, naming the iteration") {
  const auto clean = CheckTubeClaims(Clean(20));
  CHECK(clean[0].verdict == Verdict::kHolds);
  CHECK(clean[0].evidence == "0 colliding training episodes in 20 iterations, 0 in 3 evaluations");
  TubeSeries training = Clean(20);
  training.training_collisions[6] = 2;
  const auto t = CheckTubeClaims(training);
  CHECK(t[0].verdict == Verdict::kDoesNotHold);
  CHECK(t[0].evidence == "2 colliding training episodes in 20 iterations, 0 in 3 evaluations; first in training at "
                         "iteration 7");
  TubeSeries evaluation = Clean(20);
  evaluation.evaluation_collisions[2] = 1;
  CHECK(CheckTubeClaims(evaluation)[0].verdict == Verdict::kDoesNotHold);
}

TEST_CASE("CheckTubeClaims: the return improves if the last tenth beats the first, skipping NaN returns") {
  const auto up = CheckTubeClaims(Clean(20));
  CHECK(up[1].verdict == Verdict::kHolds);
  // k = 2: mean of -30.0, -29.9 against the mean of -28.2, -28.1.
  CHECK(up[1].evidence == "mean training return of the last 2 iteration(s) -28.150 against -29.950 in the first 2");
  TubeSeries down = Clean(20);
  for (double& r : down.mean_return) r = -r;
  CHECK(CheckTubeClaims(down)[1].verdict == Verdict::kDoesNotHold);
  TubeSeries flat = Clean(5);
  for (double& r : flat.mean_return) r = -1.0;
  CHECK(CheckTubeClaims(flat)[1].verdict == Verdict::kDoesNotHold);  // equal is no improvement
  TubeSeries gaps = Clean(4);
  gaps.mean_return = {NAN, -3.0, NAN, -1.0};
  const auto g = CheckTubeClaims(gaps);
  CHECK(g[1].verdict == Verdict::kHolds);
  CHECK(g[1].evidence == "mean training return of the last 1 iteration(s) -1.000 against -3.000 in the first 1");
  TubeSeries one = Clean(1);
  CHECK(CheckTubeClaims(one)[1].verdict == Verdict::kInconclusive);
}

TEST_CASE("CheckTubeClaims: empty or mismatched series are refused") {
  CHECK_THROWS_WITH(CheckTubeClaims(TubeSeries{}), Catch::Contains("no iterations"));
  TubeSeries s = Clean(4);
  s.training_collisions.pop_back();
  CHECK_THROWS_WITH(CheckTubeClaims(s), Catch::Contains("3 iterations of training collisions but 4 of returns"));
  TubeSeries e = Clean(4);
  e.evaluation_collisions.clear();
  CHECK_THROWS_WITH(CheckTubeClaims(e), Catch::Contains("no evaluations"));
}

}  // namespace
}  // namespace safedock::rl
