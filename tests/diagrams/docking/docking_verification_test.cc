// RunVerification and its pieces: classes, perturbations, summaries, replay files.
#include "safedock/diagrams/docking/docking_verification.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/primitives/vector_log_sink.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

VerificationOptions Small(std::vector<StressClass> classes, int episodes) {
  VerificationOptions o;
  o.classes = std::move(classes);
  o.episodes = episodes;
  o.search.population = 6;
  o.search.elites = 2;
  o.search.generations = 2;
  return o;
}

// Column `name` of DockingDiagram::LogColumns() in a log's value vector.
int Column(const std::string& name) {
  const auto& c = DockingDiagram::LogColumns();
  return static_cast<int>(std::find(c.begin(), c.end(), name) - c.begin());
}

TEST_CASE("verify: without a filter the random class breaks, with the seed's filter it holds") {
  DockingScenario unguarded;
  unguarded.safety_filter = SafetyFilterChoice("none");
  const auto broken = RunVerification(unguarded, Small({StressClass::kRandom}, 8), {});
  const StressClassSummary b = SummarizeStressClass(broken[0]);
  CHECK(b.violations == 8);  // the pure-RL loop leaves the funnel in every episode (docs/control.md: 100 of 100)
  CHECK_THAT(b.verdict, Catch::StartsWith("broken: 8 of 8 episodes"));
  const auto guarded = RunVerification(DockingScenario(), Small({StressClass::kRandom}, 8), {});
  const StressClassSummary g = SummarizeStressClass(guarded[0]);
  CHECK(g.violations == 0);
  CHECK(g.min_margin > 0.0);
  CHECK_THAT(g.verdict, Catch::StartsWith("holds (margin"));
  CHECK(g.episodes_with_interventions > 0);
  // The CBF filter keeps |e1| inside (its margin 0.05) but does not bound |e2|: judged on |e1| alone.
  DockingScenario cbf;
  cbf.safety_filter = SafetyFilterChoice("cbf");
  const StressClassSummary c = SummarizeStressClass(RunVerification(cbf, Small({StressClass::kRandom}, 4), {})[0]);
  CHECK(c.violations == 0);
  CHECK(c.e2_quantiles.back() > 1.0);
  CHECK(c.min_margin_e1 >= 0.05 - 1e-3);
  CHECK_THAT(c.verdict, Catch::StartsWith("holds (margin") && Catch::Contains("does not bound |e2|"));
}

TEST_CASE("verify: results do not depend on the thread count") {
  VerificationOptions o = Small({StressClass::kGreedy, StressClass::kSearch, StressClass::kNoise}, 12);
  const auto one = RunVerification(DockingScenario(), o, {});
  o.threads = 2;
  const auto two = RunVerification(DockingScenario(), o, {});
  REQUIRE(one.size() == two.size());
  for (std::size_t c = 0; c < one.size(); ++c) {
    REQUIRE(one[c].results.size() == two[c].results.size());
    for (std::size_t k = 0; k < one[c].results.size(); ++k) {
      CHECK(one[c].results[k].max_e2_norm == two[c].results[k].max_e2_norm);
      CHECK(one[c].results[k].episode_return == two[c].results[k].episode_return);
    }
  }
}

TEST_CASE("verify: saturation clips every input element at k times its RL bound") {
  VerificationEpisode e = MakeVerificationEpisode(StressClass::kSaturation, 0, DockingScenario(), Small({}, 1));
  REQUIRE(e.level == 1.0);  // the first level
  e.scenario.log_period = 0.05;
  const DockingEpisodeResult r = RunVerificationEpisode(e);
  const Eigen::VectorXd bound = e.scenario.action_upper.cwiseAbs().cwiseMax(e.scenario.action_lower.cwiseAbs());
  double reached = 0.0;
  for (int k = 0; k < r.log.num_samples(); ++k) {
    for (int i = 0; i < 9; ++i) {
      const double ratio = std::abs(r.log.value(k)[Column("u" + std::to_string(i + 1))]) / bound[i];
      CHECK(ratio <= 1.0);
      reached = std::max(reached, ratio);
    }
  }
  CHECK(reached == 1.0);  // the funnel asks for more: the clip binds
}

TEST_CASE("verify: model mismatch draws every plant parameter within +-20 % and changes the motion") {
  const VerificationOptions o = Small({}, 1);
  const VerificationEpisode e = MakeVerificationEpisode(StressClass::kMismatch, 3, DockingScenario(), o);
  const SatelliteParameters nominal;
  const std::vector<std::pair<double, double>> pairs = {
      {e.scenario.plant.body_mass, nominal.body_mass},       {e.scenario.plant.link1_mass, nominal.link1_mass},
      {e.scenario.plant.link2_length, nominal.link2_length}, {e.scenario.plant.link_radius, nominal.link_radius},
      {e.scenario.plant.shoulder.x(), nominal.shoulder.x()}, {e.scenario.plant.body_height, nominal.body_height}};
  for (const auto& [drawn, seed] : pairs) {
    CHECK(std::abs(drawn / seed - 1.0) <= 0.2);
    CHECK(drawn != seed);
  }
  VerificationEpisode same = e;
  same.scenario.plant = nominal;
  CHECK(RunVerificationEpisode(e).max_e1_norm != RunVerificationEpisode(same).max_e1_norm);
}

TEST_CASE("verify: with measurement noise the records and the log hold the true error") {
  VerificationEpisode e = MakeVerificationEpisode(StressClass::kNoise, 1, DockingScenario(), Small({}, 1));
  REQUIRE(e.level == 1e-3);
  e.scenario.log_period = 0.1;
  const DockingEpisodeResult r = RunVerificationEpisode(e);
  const auto reference = MakeScenarioReference(e.scenario);
  const double phi = MakeScenarioFunnel(e.scenario).phi(0.0);
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9), u(9);
  for (int k = 0; k < r.log.num_samples(); ++k) {
    const auto v = r.log.value(k);
    reference->Evaluate(r.log.time(k), y_ref, y_ref_dot, y_ref_ddot);
    const auto truth = FunnelController::Compute(phi, v.head(9) - y_ref, v.segment(9, 9) - y_ref_dot, u);
    CHECK(v[Column("e2_norm")] == Approx(truth.e2_norm).epsilon(1e-12));
    CHECK(r.max_e2_norm >= truth.e2_norm);
  }
}

TEST_CASE("verify: a replay folder reads back the episode, which runs bit for bit again") {
  testing::TempFolder dir("verify_replay");
  const auto reports = RunVerification(DockingScenario(), Small({StressClass::kSearch, StressClass::kMismatch}, 12), {});
  for (const StressClassReport& report : reports) {
    REQUIRE(!report.worst.empty());
    const std::string folder = (dir.path / StressClassName(report.stress)).string();
    WriteVerificationEpisode(folder, report.worst[0], report.worst_results[0]);
    DockingEpisodeResult expected;
    const VerificationEpisode back = LoadVerificationEpisode(folder, &expected);
    CHECK(back.seed == report.worst[0].seed);
    CHECK(back.policy == report.worst[0].policy);
    CHECK(back.actions == report.worst[0].actions);
    CHECK(back.scenario.plant.body_mass == report.worst[0].scenario.plant.body_mass);
    CHECK(expected.max_e2_norm == report.worst_results[0].max_e2_norm);
    const DockingEpisodeResult again = RunVerificationEpisode(back);
    CHECK(again.max_e2_norm == expected.max_e2_norm);
    CHECK(again.episode_return == expected.episode_return);
    CHECK(again.steps == expected.steps);
  }
  CHECK_THROWS_WITH(LoadVerificationEpisode((dir.path / "none").string(), nullptr), Catch::Contains("is not a folder"));
}

// A report of `levels` with results whose max |e2| are `e2` (1 or more: left the funnel).
StressClassReport Synthetic(StressClass stress, const std::vector<double>& e2, const std::vector<double>& levels) {
  StressClassReport r;
  r.stress = stress;
  for (std::size_t k = 0; k < e2.size(); ++k) {
    DockingEpisodeResult x;
    x.max_e2_norm = e2[k];
    x.max_e1_norm = 0.5 * e2[k];
    x.filter = "dwell_time_funnel";  // a funnel-law filter: |e2| counts
    r.results.push_back(x);
    r.levels.push_back(levels.empty() ? NAN : levels[k]);
  }
  return r;
}

TEST_CASE("verify: summaries count, take nearest-rank quantiles and say where a sweep breaks") {
  std::vector<double> e2;
  for (int k = 100; k >= 1; --k) e2.push_back(0.01 * k);  // 1.00 (a violation), 0.99, ..., 0.01
  const StressClassSummary s = SummarizeStressClass(Synthetic(StressClass::kRandom, e2, {}));
  CHECK(s.violations == 1);
  CHECK(s.e2_quantiles == std::vector<double>{0.01, 0.5, 0.9, 0.99, 1.0});
  CHECK(s.min_margin == 0.0);
  CHECK(s.verdict == "broken: 1 of 100 episodes left the funnel");
  const StressClassSummary sat =
      SummarizeStressClass(Synthetic(StressClass::kSaturation, {1.0, 0.9, 0.8, 1.2, 0.7, 0.6}, {1, 2, 3, 1, 2, 3}));
  CHECK(sat.levels.size() == 3);
  CHECK(sat.levels[0].violations == 2);
  CHECK(sat.verdict == "broken at k = 1 (2 of 2 episodes left the funnel); holds for k >= 2");
  const StressClassSummary noise =
      SummarizeStressClass(Synthetic(StressClass::kNoise, {0.5, 0.9, 1.0, 0.5, 0.95, 0.99}, {1e-3, 1e-2, 1e-1, 1e-3, 1e-2, 1e-1}));
  CHECK(noise.verdict == "broken at sigma = 0.1 (1 of 2 episodes left the funnel); holds for sigma <= 0.01");
  const StressClassSummary all = SummarizeStressClass(Synthetic(StressClass::kNoise, {1.0, 1.0}, {1e-3, 1e-2}));
  CHECK_THAT(all.verdict, Catch::StartsWith("broken at every level (at the mildest, sigma = 0.001"));
}

TEST_CASE("verify: bad options are refused with the option's name") {
  VerificationOptions o = Small({StressClass::kRandom}, 0);
  CHECK_THROWS_WITH(RunVerification(DockingScenario(), o, {}), Catch::Contains("episodes = 0"));
  o = Small({}, 5);
  CHECK_THROWS_WITH(RunVerification(DockingScenario(), o, {}), Catch::Contains("no stress class"));
  o = Small({StressClass::kSaturation}, 5);
  o.saturation_levels = {2.0, -1.0};
  CHECK_THROWS_WITH(RunVerification(DockingScenario(), o, {}), Catch::Contains("saturation level -1"));
  CHECK_THROWS_WITH(ParseStressClass("adversary"), Catch::Contains("expected one of random, greedy, search"));
}

}  // namespace
}  // namespace safedock

namespace safedock {
namespace {

TEST_CASE("verify: driven to the boundary with saturated actuators, an integrator that gives up counts as an exit") {
  const VerificationOptions o = Small({StressClass::kSaturation}, 1);
  int singular = 0, checked = 0;
  for (int index = 0; index < 9 * 30 && singular == 0; index += 9) {  // level k = 1, every 9th episode
    const VerificationEpisode e = MakeVerificationEpisode(StressClass::kSaturation, index, DockingScenario(), o);
    REQUIRE(e.level == 1.0);
    const DockingEpisodeResult r = RunVerificationEpisode(e);  // would throw IntegrationFailure without the rule
    ++checked;
    if (!r.violation_singular) continue;
    ++singular;
    CHECK(r.violated);
    CHECK(TrueErrorLeftFunnel(r));
    CHECK(std::max(r.max_e1_norm, r.max_e2_norm) >= 0.999);
    CHECK_THAT(r.violation_message, Catch::Contains("could not go on") && Catch::Contains("singular"));
    CHECK(r.end_time < e.scenario.horizon);
  }
  INFO(checked << " episodes checked");
  CHECK(singular == 1);
}

}  // namespace
}  // namespace safedock
