// A small program that registers its own safety filter and runs the scenario file it
// is given, which chooses the filter by name (docs/control.md, "Writing a safety
// filter"):
//
//   run_user_filter SCENARIO.yaml [EPISODES]
//
// Prints one line per episode of the uniformly random policy; exits 1 on an error.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>

#include "joint_pd_filter.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/control/uniform_random_policy.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [EPISODES]\n", argv[0]);
    return 2;
  }
  try {
    safedock::example::RegisterJointPdFilter();  // before the scenario that names it is read
    safedock::DockingScenario scenario = safedock::LoadDockingScenario(argv[1]);
    scenario.log_period = 0.0;
    const int episodes = argc == 3 ? std::atoi(argv[2]) : 3;
    const auto policy =
        std::make_shared<safedock::UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper);
    const safedock::DockingDiagram loop = safedock::MakeDockingDiagram(scenario, policy);
    for (int k = 0; k < episodes; ++k) {
      const safedock::DockingEpisodeResult r = safedock::RunDockingEpisode(loop, static_cast<std::uint64_t>(k));
      std::printf("episode %d: filter %s, %zu interventions, max |e1| %.17g, return %.17g, %s\n", k,
                  r.filter.c_str(), r.onsets.size(), r.max_e1_norm, r.episode_return,
                  r.violated ? "LEFT THE FUNNEL" : "inside the funnel");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_user_filter: %s\n", e.what());
    return 1;
  }
}
