// The guarded docking loop of the seed: with the funnel, no policy can drive the
// error out of the funnel; without it, a random policy does.
#include "safedock/diagrams/docking/docking_episode.h"

#include <catch2/catch.hpp>

#include "examples/user_filter/joint_pd_filter.h"

#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock {
namespace {

std::shared_ptr<const Policy> RandomPolicy(const DockingScenario& s) {
  return std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
}

TEST_CASE("Funnel on: the zero policy tracks the seed's reference inside the funnel") {
  const DockingScenario scenario;
  const DockingDiagram docking = MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(18, 9));
  const DockingEpisodeResult r = RunDockingEpisode(docking, 0);
  INFO(r.violation_message);
  CHECK_FALSE(r.violated);
  CHECK(r.end_time == scenario.horizon);
  CHECK(r.max_e1_norm < 1.0);
  CHECK(r.max_e2_norm < 1.0);
  // Without any input the arm cannot follow a moving reference: the funnel must act.
  CHECK(r.onsets.size() >= 1);
  REQUIRE(r.log.num_samples() == 601);
  CHECK(r.log.time(600) == Approx(60.0));
}

TEST_CASE("Funnel on: 100 seeds of the random policy never leave the funnel, and the activation never chatters") {
  const DockingScenario scenario;
  const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
  double worst_e1 = 0.0, worst_e2 = 0.0;
  size_t most_onsets = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const DockingEpisodeResult r = RunDockingEpisode(docking, seed);
    INFO("seed " << seed << ": " << r.violation_message);
    REQUIRE_FALSE(r.violated);
    worst_e1 = std::max(worst_e1, r.max_e1_norm);
    worst_e2 = std::max(worst_e2, r.max_e2_norm);
    most_onsets = std::max(most_onsets, r.onsets.size());
    // Dwell time: an onset keeps alpha > 0 for at least t_d, so onsets are at least
    // t_d apart, hence at most T / t_d + 1 = 61 per episode.
    for (size_t k = 1; k < r.onsets.size(); ++k) CHECK(r.onsets[k] - r.onsets[k - 1] >= scenario.dwell_time);
    CHECK(r.onsets.size() <= 61);
  }
  INFO("worst |e1| " << worst_e1 << ", worst |e2| " << worst_e2 << ", most onsets " << most_onsets);
  CHECK(worst_e1 < 1.0);
  CHECK(worst_e2 < 1.0);
  CHECK(most_onsets <= 20);  // observed at most 10; the structural bound is 61
}

TEST_CASE("Funnel off: the random policy leaves the funnel, and the run says when") {
  DockingScenario scenario;
  scenario.safety_filter = SafetyFilterChoice("none");
  const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
  REQUIRE(!docking.contract().guarded);
  int violations = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const DockingEpisodeResult r = RunDockingEpisode(docking, seed);
    if (!r.violated) continue;
    ++violations;
    INFO(r.violation_message);
    CHECK(r.violation_which == "e1");
    CHECK(r.violation_time > 0.0);
    CHECK(r.violation_time < scenario.horizon);
    CHECK(r.end_time == r.violation_time);
    // The witness stopped the run on the funnel boundary |e| = 1/phi.
    CHECK(r.violation_value == Approx(1.0).margin(1e-6));
    CHECK_THAT(r.violation_message, Catch::Contains("funnel_monitor") && Catch::Contains("t = "));
    // The last logged sample is before the exit and inside the funnel.
    REQUIRE(r.log.num_samples() > 0);
    CHECK(r.log.time(r.log.num_samples() - 1) <= r.violation_time);
  }
  CHECK(violations >= 8);
}

TEST_CASE("The docking diagram is refused with a policy of the wrong size") {
  const DockingScenario scenario;
  CHECK_THROWS_WITH(MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(10, 9)),
                    Catch::Contains("the policy maps 10 observations to 9 actions; the loop gives 18"));
  CHECK_THROWS_WITH(MakeDockingDiagram(scenario, nullptr), Catch::Contains("the policy is null"));
  const std::string dot = MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(18, 9)).diagram->GetGraphvizString();
  CHECK_THAT(dot, Catch::Contains("funnel_controller") && Catch::Contains("activation") &&
                      Catch::Contains("safety_filter"));
}

}  // namespace
}  // namespace safedock

namespace safedock {
namespace {

TEST_CASE("Without the trajectory log (log_period 0, as in training) an episode has the same outcome") {
  DockingScenario logged;
  DockingScenario silent;
  silent.log_period = 0.0;
  const DockingDiagram a = MakeDockingDiagram(logged, RandomPolicy(logged));
  const DockingDiagram b = MakeDockingDiagram(silent, RandomPolicy(silent));
  REQUIRE(b.logger == nullptr);
  for (std::uint64_t seed : {3u, 4u}) {
    const DockingEpisodeResult ra = RunDockingEpisode(a, seed);
    const DockingEpisodeResult rb = RunDockingEpisode(b, seed);
    CHECK(rb.log.num_samples() == 0);
    CHECK_FALSE(rb.violated);
    // The log is sampled from the dense output and never stops the integrator, so
    // both runs take the same steps and agree to the bit.
    CHECK(rb.steps == ra.steps);
    CHECK(rb.max_e1_norm == ra.max_e1_norm);
    CHECK(rb.max_e2_norm == ra.max_e2_norm);
    CHECK(rb.onsets == ra.onsets);
    CHECK(rb.releases == ra.releases);
  }
}


// --- Regressions of RunDockingEpisode used through the public API -------------------

TEST_CASE("RunDockingEpisode refuses a learning diagram (it has no policy) with a clear error") {
  const DockingDiagram learning = MakeLearningDockingDiagram(DockingScenario(), DockingObservation::kFull);
  CHECK_THROWS_WITH(RunDockingEpisode(learning, 0),
                    Catch::Contains("has no policy block") && Catch::Contains("DockingEnvironment"));
  DockingDiagram empty;
  CHECK_THROWS_WITH(RunDockingEpisode(empty, 0), Catch::Contains("holds no diagram"));
}

TEST_CASE("RunDockingEpisode with log_period 0, and a log whose period was edited to 0 after building") {
  DockingScenario silent;
  silent.log_period = 0.0;
  const DockingDiagram a = MakeDockingDiagram(silent, std::make_shared<ZeroPolicy>(18, 9));
  CHECK(a.logger == nullptr);
  const DockingEpisodeResult ra = RunDockingEpisode(a, 0);
  CHECK(ra.log.num_samples() == 0);
  CHECK(ra.end_time == 60.0);
  // The diagram keeps its scenario: editing the copy it holds cannot make the log's
  // reservation divide by zero (the old code reserved horizon / 0 samples).
  DockingDiagram b = MakeDockingDiagram(DockingScenario(), std::make_shared<ZeroPolicy>(18, 9));
  REQUIRE(b.logger != nullptr);
  b.scenario.log_period = 0.0;
  const DockingEpisodeResult rb = RunDockingEpisode(b, 0);
  CHECK(rb.max_e1_norm == Approx(ra.max_e1_norm).margin(1e-9));
  DockingScenario dense;
  dense.log_period = 1e-9;  // 6e10 samples
  const DockingDiagram c = MakeDockingDiagram(dense, std::make_shared<ZeroPolicy>(18, 9));
  CHECK_THROWS_WITH(RunDockingEpisode(c, 0), Catch::Contains("log samples is more than 1e8"));
}

TEST_CASE("The diagram runs under the scenario it was built from, and says which filter guards it") {
  DockingScenario off;
  off.safety_filter = SafetyFilterChoice("none");
  const DockingDiagram guarded = MakeDockingDiagram(DockingScenario(), std::make_shared<ZeroPolicy>(18, 9));
  const DockingDiagram unguarded = MakeDockingDiagram(off, std::make_shared<ZeroPolicy>(18, 9));
  CHECK(guarded.contract().guarded);
  CHECK_FALSE(unguarded.contract().guarded);
  CHECK(guarded.diagram->get_name() == "guarded_docking");
  CHECK(unguarded.diagram->get_name() == "unguarded_docking");
  CHECK(guarded.filter_name() == "dwell_time_funnel");
  CHECK(unguarded.filter_name() == "none");
  CHECK(RunDockingEpisode(guarded, 0).filter == "dwell_time_funnel");
  CHECK(RunDockingEpisode(unguarded, 0).filter == "none");
  CHECK(guarded.contract().bounds_e2);  // the funnel controller measures |e2|: no monitor
  CHECK(guarded.monitor == nullptr);
  CHECK(unguarded.monitor != nullptr);
}

TEST_CASE("Every safety filter of the scenario, and a user's, guards the random policy's loop") {
  // The random policy leaves the funnel unguarded (100 of 100 episodes in docs/control.md);
  // each filter keeps it inside on these seeds.
  for (const char* kind : {"dwell_time_funnel", "funnel", "cbf"}) {
    DockingScenario s;
    s.log_period = 0.0;
    s.safety_filter = SafetyFilterChoice(kind);
    const DockingDiagram d =
        MakeDockingDiagram(s, std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper));
    INFO(d.filter_name());
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const DockingEpisodeResult r = RunDockingEpisode(d, seed);
      CHECK_FALSE(r.violated);
      CHECK(r.max_e1_norm < 1.0);
      CHECK(r.onsets.size() >= 1);
      CHECK(r.peak_correction > 0.0);
    }
  }
  DockingScenario s;
  s.log_period = 0.0;
  auto user = std::make_shared<example::JointPdFilter>(MakeScenarioFunnel(s), 4.0, 4.0);
  DockingLoopOptions options;
  options.filter = user;
  const DockingDiagram d =
      MakeDockingDiagram(s, std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper), options);
  CHECK(d.filter_name() == "joint_pd");
  CHECK(d.monitor != nullptr);  // a SafetyFilter measures no |e2|: the loop's monitor does
  const DockingEpisodeResult r = RunDockingEpisode(d, 0);
  CHECK(r.filter == "joint_pd");
  CHECK(r.onsets.size() >= 1);  // it acted
  CHECK(r.intervention_cost > 0.0);
  struct WrongSize final : SafetyFilter {
    std::string name() const override { return "wrong"; }
    int state_size() const override { return 4; }
    int output_size() const override { return 2; }
    int input_size() const override { return 2; }
    double Filter(const SafetyFilterInput&, Eigen::Ref<Eigen::VectorXd>) const override { return 0.0; }
  };
  options.filter = std::make_shared<WrongSize>();
  CHECK_THROWS_WITH(MakeDockingDiagram(s, std::make_shared<ZeroPolicy>(18, 9), options),
                    Catch::Contains("safety filter 'wrong' has sizes (state 4, output 2, input 2)"));
}

}  // namespace
}  // namespace safedock
