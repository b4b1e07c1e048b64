// Regression of DockingEnvironment's episodes (the training path: no log, the action
// fixed on the input port each step) for a fixed action sequence per seed.
//
// The expected values were recorded from commit 5f34706 (CVODE BDF, rtol 1e-6,
// atol 1e-8, max_step 0.05 s). A change of the simulator's numerics may move them
// by the integrator's error only. Measured on these episodes, the four methods the
// event tests accept (CVODE BDF, CVODE Adams, ARKODE Dormand-Prince, RK4 with h = 1
// ms) differed by at most 5.1e-6 in max |e1|, 4.5e-5 in max |e2|, 1.4e-4 in the
// return and the intervention cost, and 4e-7 s in the exit time; the tolerances
// are about three times that. Interventions are counted exactly.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/learning/docking/docking_environment.h"

namespace safedock::rl {
namespace {

struct Outcome {
  std::uint64_t seed;
  int steps;
  double episode_return;
  double end_time;
  double interventions;
  double max_e1;
  double max_e2;  ///< funnel on only (off: the value at the last step before the exit)
  double intervention_cost;
};

const std::vector<Outcome> kFunnelOn = {
    {0, 60, -40.084516443504967, 60, 5, 0.60217864148257616, 0.97263589995018684, 44.771321864186},
    {1, 60, -33.688180658027072, 60, 6, 0.60066393463649204, 0.97156151239988864, 38.368225785226933},
    {2, 60, -42.528303818772216, 60, 1, 0.6020846491532601, 0.98049609781915981, 47.179757310534086},
};

const std::vector<Outcome> kFunnelOff = {
    {0, 3, -59.301349230619586, 2.7236494872582964, 0, 1.0, 0.0, 0.0},
    {1, 2, -60.205160984275778, 1.9295636293019085, 0, 1.0, 0.0, 0.0},
    {2, 2, -60.192747306936013, 1.9430739280721241, 0, 1.0, 0.0, 0.0},
};

double Metric(const EpisodeMetrics& m, const std::string& name) {
  for (const auto& [n, v] : m) {
    if (n == name) return v;
  }
  FAIL("no metric " << name);
  return 0.0;
}

// Runs one episode with actions drawn uniformly from [-1, 1]^9 by mt19937_64(seed).
void CheckEpisode(DockingEnvironment* env, const Outcome& expected, bool funnel) {
  INFO("seed " << expected.seed << (funnel ? ", funnel on" : ", funnel off"));
  Eigen::VectorXd observation(env->observation_size()), action(env->action_size());
  env->Reset(expected.seed, observation);
  std::mt19937_64 rng(expected.seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double episode_return = 0.0;
  int steps = 0;
  while (!env->done()) {
    for (Eigen::Index i = 0; i < action.size(); ++i) action[i] = uniform(rng);
    episode_return += env->Step(action, observation).reward;
    ++steps;
  }
  const EpisodeMetrics m = env->GetEpisodeMetrics();
  CHECK(steps == expected.steps);
  CHECK(episode_return == Approx(expected.episode_return).margin(5e-4));
  CHECK(Metric(m, "end_time") == Approx(expected.end_time).margin(2e-6));
  CHECK(Metric(m, "interventions") == expected.interventions);
  CHECK(Metric(m, "max_e1") == Approx(expected.max_e1).margin(2e-5));
  CHECK(Metric(m, "violated") == (funnel ? 0.0 : 1.0));
  if (funnel) {
    CHECK(Metric(m, "max_e2") == Approx(expected.max_e2).margin(2e-4));
    CHECK(Metric(m, "intervention_cost") == Approx(expected.intervention_cost).margin(5e-4));
  }
}

TEST_CASE("DockingEnvironment episodes keep today's outcomes") {
  for (bool funnel : {true, false}) {
    DockingScenario scenario;
    scenario.safety_filter = FunnelSwitched(scenario.safety_filter, funnel);
    scenario.log_period = 0.0;
    // Recorded when the only exit test was the continuous one (the monitor's witness
    // stops the run where |e| reaches the radius); the sampled test ends episodes at
    // the step instants and does not depend on locating the exit.
    DockingEnvironment env(DockingTask::Make(scenario, DockingObservation::kFull, FunnelExitTest::kContinuousNorm));
    for (const Outcome& expected : funnel ? kFunnelOn : kFunnelOff) CheckEpisode(&env, expected, funnel);
  }
}

}  // namespace
}  // namespace safedock::rl
