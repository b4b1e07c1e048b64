// Regression of the guarded docking loop's episode outcomes: max |e1|, max |e2|,
// the interventions (onsets of alpha > 0) and, without the funnel, where the error
// leaves it, for fixed seeds of the scenario's default integrator.
//
// The expected values were recorded from commit 5f34706 (CVODE BDF, rtol 1e-6,
// atol 1e-8, max_step 0.05 s, the integrator stopped at every 0.1 s log sample).
// Any later change of the simulator's numerics (where it steps, how it restarts,
// how it samples the log, which method is the default) may move them by the
// integrator's error, no more. The tolerances are that error, measured: on these
// seeds the four methods the event tests accept (CVODE BDF, CVODE Adams, ARKODE
// Dormand-Prince at rtol 1e-6, and RK4 with h = 1 ms, an independent reference)
// differed by at most 1.5e-5 in max |e1|, 5.4e-5 in max |e2| (both are sampled at
// the accepted steps, h <= 0.05 s), 1.1e-6 s in the exit time and 1.4e-4 in the
// return; each tolerance below is about three times that. The number of
// interventions is an integer and must not change at all. Onset times are
// crossings of the window maximum with lambda, often grazing: today's four
// methods place them up to 1.4e-2 s apart, so they are checked to 2e-2 s.
#include <cstdint>
#include <memory>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock {
namespace {

constexpr double kMaxE1Tolerance = 5e-5;
constexpr double kMaxE2Tolerance = 2e-4;
constexpr double kOnsetTolerance = 2e-2;     // seconds
constexpr double kExitTimeTolerance = 3e-6;  // seconds

struct GuardedOutcome {
  std::uint64_t seed;
  double max_e1;
  double max_e2;
  std::vector<double> onsets;
};

struct UnguardedOutcome {
  std::uint64_t seed;
  double exit_time;
};

// The default scenario (trajectory log every 0.1 s), uniformly random policy.
const std::vector<GuardedOutcome> kLogged = {
    {0, 0.60217907176092855, 0.97263377993851141, {1.224542139, 45.6572478, 49.77742295, 53.97851964, 56.29131425}},
    {1, 0.60066932283769614, 0.9715614920489245,
     {0.8049501019, 6.533716568, 11.29315181, 14.11548092, 22.56534582, 33.48360099}},
    {2, 0.60208689240053659, 0.98049588969571433, {0.7128912698}},
    {3, 0.6103452269625913, 0.98784469998997526,
     {1.232207997, 3.694226596, 12.73996324, 14.53758108, 19.6602445, 27.14999053, 29.34588149, 42.22516418,
      44.56942715}},
    {4, 0.60523703975796117, 0.98399568728711484,
     {0.7121047653, 2.80625206, 6.90505721, 14.92216266, 17.49968211, 22.35878933, 27.2320699, 31.80214655,
      43.50996838}},
};

// The same without the log (log_period 0, as training runs).
const std::vector<GuardedOutcome> kSilent = {
    {0, 0.60217895633075513, 0.97263386840819421, {1.224541927, 45.65726355, 49.77741409, 53.97851669, 56.29130394}},
    {1, 0.600667619952438, 0.97156374216307928,
     {0.8049523803, 6.53375735, 11.29313992, 14.11549362, 22.56535905, 33.48364176}},
    {2, 0.60208630388886131, 0.98049163286934093, {0.7128916664}},
    {3, 0.61034497948537603, 0.98784233379101016,
     {1.232207534, 3.69419501, 12.73996006, 14.53761405, 19.66020068, 27.14998766, 29.34592083, 42.2251956,
      44.56948826}},
    {4, 0.60523704562151048, 0.98399540666367669,
     {0.7121035849, 2.806265638, 6.905057594, 14.92215563, 17.4996658, 22.35879642, 27.23213918, 31.80221867,
      43.50997414}},
};

// The zero policy, seed 0, default scenario.
const GuardedOutcome kZeroPolicy = {
    0, 0.58087086749773764, 0.90374295954814232,
    {2.061700138, 11.56287093, 20.79174236, 25.25057618, 29.29175799, 32.03301176, 36.51574066, 38.9050752,
     43.51439862}};

// Funnel off, random policy: the error leaves the funnel through |e1| = 1.
const std::vector<UnguardedOutcome> kUnguarded = {
    {0, 2.7236494198897434}, {1, 1.9295635773731732}, {2, 1.9430738911113368},
    {3, 2.4767140698670689}, {4, 1.8026345500862107},
};

std::shared_ptr<const Policy> RandomPolicy(const DockingScenario& s) {
  return std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
}

void CheckGuarded(const DockingEpisodeResult& r, const GuardedOutcome& expected) {
  INFO("seed " << expected.seed << ", " << r.steps << " steps: " << r.violation_message);
  REQUIRE_FALSE(r.violated);
  CHECK(r.end_time == 60.0);
  CHECK(r.max_e1_norm == Approx(expected.max_e1).margin(kMaxE1Tolerance));
  CHECK(r.max_e2_norm == Approx(expected.max_e2).margin(kMaxE2Tolerance));
  REQUIRE(r.onsets.size() == expected.onsets.size());
  for (size_t k = 0; k < r.onsets.size(); ++k) CHECK(r.onsets[k] == Approx(expected.onsets[k]).margin(kOnsetTolerance));
}

TEST_CASE("Guarded episodes of the default scenario keep today's outcomes") {
  const DockingScenario scenario;
  const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
  for (const GuardedOutcome& expected : kLogged) {
    CheckGuarded(RunDockingEpisode(docking, expected.seed), expected);
  }
  const DockingDiagram zero = MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(18, 9));
  CheckGuarded(RunDockingEpisode(zero, kZeroPolicy.seed), kZeroPolicy);
}

TEST_CASE("Guarded episodes without the trajectory log keep today's outcomes") {
  DockingScenario scenario;
  scenario.log_period = 0.0;
  const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
  for (const GuardedOutcome& expected : kSilent) {
    CheckGuarded(RunDockingEpisode(docking, expected.seed), expected);
  }
}

TEST_CASE("Unguarded episodes leave the funnel where they did") {
  for (double log_period : {0.1, 0.0}) {
    DockingScenario scenario;
    scenario.safety_filter = SafetyFilterChoice("none");
    scenario.log_period = log_period;
    const DockingDiagram docking = MakeDockingDiagram(scenario, RandomPolicy(scenario));
    for (const UnguardedOutcome& expected : kUnguarded) {
      const DockingEpisodeResult r = RunDockingEpisode(docking, expected.seed);
      INFO("seed " << expected.seed << ", log period " << log_period);
      REQUIRE(r.violated);
      CHECK(r.violation_which == "e1");
      CHECK(r.violation_time == Approx(expected.exit_time).margin(kExitTimeTolerance));
      CHECK(r.max_e1_norm == Approx(1.0).margin(1e-9));  // the witness stops on the boundary
      CHECK(r.onsets.empty());
    }
  }
}

}  // namespace
}  // namespace safedock
