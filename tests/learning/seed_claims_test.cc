#include "safedock/learning/docking/seed_claims.h"

#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

namespace safedock::rl {
namespace {

// n iterations; evaluations every 50 (and at 0); returns on > off by `gap`.
ExperimentSeries Series(int n, double gap) {
  ExperimentSeries s;
  for (ArmSeries* a : {&s.funnel_on, &s.funnel_off}) {
    a->mean_return.assign(static_cast<std::size_t>(n), 0.0);
    a->training_violations.assign(static_cast<std::size_t>(n), 0.0);
    for (int k = 0; k <= n; k += 50) {
      a->evaluation_iteration.push_back(k);
      a->evaluation_violations.push_back(0.0);
      a->evaluation_interventions.push_back(0.0);
    }
  }
  for (int i = 0; i < n; ++i) {
    s.funnel_on.mean_return[static_cast<std::size_t>(i)] = -10.0 + 0.01 * i + gap;
    s.funnel_off.mean_return[static_cast<std::size_t>(i)] = -10.0 + 0.01 * i;
  }
  const std::size_t e = s.funnel_off.evaluation_violations.size();
  for (std::size_t k = 0; k < e; ++k) {
    s.funnel_off.evaluation_violations[k] = 100.0;                        // no learning without the funnel
    s.funnel_on.evaluation_interventions[k] = 400.0 - 400.0 * k / e;      // falling
  }
  return s;
}

TEST_CASE("CheckSeedClaims: all four hold on a series that shows them at full length") {
  ExperimentSeries s = Series(500, 5.0);
  // Violations without the funnel start falling at 350 and reach zero at the end.
  auto& v = s.funnel_off.evaluation_violations;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const int it = s.funnel_off.evaluation_iteration[k];
    v[k] = it < 350 ? 100.0 : 100.0 * (500 - it) / 150.0;
  }
  const auto claims = CheckSeedClaims(s);
  REQUIRE(claims.size() == 4);
  for (const auto& c : claims) {
    INFO(c.claim << ": " << c.evidence);
    CHECK(c.verdict == Verdict::kHolds);
  }
  CHECK(claims[2].evidence.find("below 90% of the start from iteration 400") != std::string::npos);
}

TEST_CASE("CheckSeedClaims: a full-length run that contradicts the claims") {
  ExperimentSeries s = Series(500, -5.0);       // the funnel run's return below
  s.funnel_on.training_violations[41] = 2.0;    // two violating episodes in iteration 42
  for (double& x : s.funnel_on.evaluation_interventions) x = 300.0;  // flat
  const auto claims = CheckSeedClaims(s);
  CHECK(claims[0].verdict == Verdict::kDoesNotHold);
  CHECK(claims[0].evidence == "2 violating episodes, the first in training iteration 42");
  CHECK(claims[1].verdict == Verdict::kDoesNotHold);
  CHECK(claims[2].verdict == Verdict::kDoesNotHold);  // still 100 of 100 at 500
  CHECK(claims[3].verdict == Verdict::kDoesNotHold);
}

TEST_CASE("CheckSeedClaims: a short run is inconclusive where the claim is about the end of training") {
  ExperimentSeries s = Series(100, -5.0);
  for (double& x : s.funnel_on.evaluation_interventions) x = 300.0;
  const auto claims = CheckSeedClaims(s);
  CHECK(claims[0].verdict == Verdict::kInconclusive);  // none so far, but not the seed's length
  CHECK(claims[0].evidence.find("100 of the paper's ~500 iterations") != std::string::npos);
  CHECK(claims[1].verdict == Verdict::kInconclusive);
  CHECK(claims[2].verdict == Verdict::kInconclusive);
  CHECK(claims[2].evidence.find("never below 90% of the start") != std::string::npos);
  CHECK(claims[3].verdict == Verdict::kInconclusive);
  // A violation with the funnel decides claim 1 at any length.
  s.funnel_on.evaluation_violations.back() = 1.0;
  CHECK(CheckSeedClaims(s)[0].verdict == Verdict::kDoesNotHold);
  CHECK(std::string(VerdictName(Verdict::kInconclusive)) == "inconclusive");
}

TEST_CASE("CheckSeedClaims refuses empty or inconsistent series") {
  ExperimentSeries s = Series(10, 1.0);
  s.funnel_off.training_violations.pop_back();
  CHECK_THROWS_AS(CheckSeedClaims(s), std::invalid_argument);
  ExperimentSeries t = Series(10, 1.0);
  t.funnel_on.evaluation_interventions.clear();
  CHECK_THROWS_AS(CheckSeedClaims(t), std::invalid_argument);
  ExperimentSeries u;
  CHECK_THROWS_AS(CheckSeedClaims(u), std::invalid_argument);
}

}  // namespace
}  // namespace safedock::rl
