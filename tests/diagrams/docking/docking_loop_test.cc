// The guarded docking loop of the seed: with the funnel, no policy can drive the
// error out of the funnel; without it, a random policy does.
#include "safedock/diagrams/docking/docking_episode.h"

#include <catch2/catch.hpp>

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
  scenario.funnel_enabled = false;
  const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
  REQUIRE(docking.funnel == nullptr);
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

}  // namespace
}  // namespace safedock
