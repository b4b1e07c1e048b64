#include "simulate_command.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "docking_runs.h"
#include "episode_clearance.h"
#include "open_loop.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/output_folder.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/docking/docking_episode_figures.h"
#include "safedock/diagrams/docking/docking_summary.h"
#include "safedock/diagrams/docking/docking_verification.h"
#include "safedock/learning/docking/learned_policy.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock::apps {

namespace {

DockingScenario ScenarioFrom(const std::string& config, const std::string& funnel, const std::string& filter) {
  DockingScenario scenario = config.empty() ? DockingScenario() : LoadScenarioFile(config);
  ApplyGuardOptionsOf(funnel, filter, &scenario);
  return scenario;
}

struct Episodes {
  DockingDiagram docking;
  std::function<std::uint64_t(int)> seed_of;  // the policy generator's seed of episode k
};

// The episodes' diagram: the built-in policies, or a checkpoint's trained policy
// (observing what it was trained on) under --config's scenario or its training scenario.
Episodes EpisodesFrom(const SimulateOptions& options) {
  if (options.policy == "zero" || options.policy == "random") {
    const DockingScenario s = ScenarioFrom(options.config, options.funnel, options.filter);
    const std::uint64_t first = options.seed.value_or(0);
    auto seed_of = [first](int k) { return first + static_cast<std::uint64_t>(k); };
    DockingLoopOptions loop;
    loop.clearance = MakeScenarioClearance(s);
    if (options.policy == "zero") return {MakeDockingDiagram(s, std::make_shared<ZeroPolicy>(18, 9), loop), seed_of};
    return {MakeDockingDiagram(s, std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper), loop),
            seed_of};
  }
  RequireRegularFile(options.policy, "--policy checkpoint");  // a FIFO would block the reading for ever
  std::error_code error;
  if (!std::filesystem::is_regular_file(options.policy, error)) {
    throw std::invalid_argument("--policy is '" + options.policy + "', expected zero, random or a checkpoint file");
  }
  const rl::TrainedDockingPolicy trained = rl::LoadTrainedDockingPolicy(options.policy, options.deterministic);
  DockingScenario s = options.config.empty() ? trained.scenario : LoadScenarioFile(options.config);
  ApplyGuardOptionsOf(options.funnel, options.filter, &s);
  if (s.log_period <= 0.0) s.log_period = 0.1;  // training scenarios log nothing
  const std::uint64_t seed = options.seed.value_or(trained.evaluation_seed);
  DockingLoopOptions loop = trained.LoopOptions();
  loop.clearance = MakeScenarioClearance(s);
  return {MakeDockingDiagram(s, trained.policy, loop),
          [seed](int k) { return rl::TrainedDockingPolicy::EpisodeSeed(seed, k); }};
}

std::string PolicyLabel(const SimulateOptions& options) {
  if (options.policy == "zero" || options.policy == "random") return options.policy + " policy";
  return std::string(options.deterministic ? "deterministic" : "stochastic") + " policy " + options.policy;
}

nlohmann::ordered_json SummaryHeader(const SimulateOptions& options, const DockingScenario& scenario,
                                     const std::string& filter) {
  return {{"scenario",
           {{"funnel", scenario.safety_filter.guarded()},
            {"filter", filter},
            {"policy", options.policy},
            {"deterministic", options.deterministic},
            {"horizon", scenario.horizon},
            {"lambda", scenario.lambda},
            {"dwell_time", scenario.dwell_time},
            {"config", options.config.empty() ? "built-in" : options.config}}}};
}

// --replay: the verify episode exactly as verify ran it (checked bit for bit), then once
// more with a trajectory log for the CSV and the figures.
int RunReplay(const SimulateOptions& options) {
  if (!options.config.empty() || !options.funnel.empty() || !options.filter.empty() || options.seed ||
      options.policy != "random" || options.episodes != 10 || options.deterministic) {
    throw UsageError("--replay runs the episode as recorded: --config, --policy, --deterministic, "
                                "--funnel, --filter, --episodes and --seed do not apply");
  }
  DockingEpisodeResult expected;
  VerificationEpisode episode = LoadVerificationEpisode(options.replay, &expected);
  const DockingEpisodeResult exact = RunVerificationEpisode(episode);
  if (const std::string d = ReplayDifferences(expected, exact); !d.empty()) {
    throw std::runtime_error("--replay " + options.replay + " did not reproduce the recorded episode:" + d);
  }
  std::printf("replayed %s (%s episode %d, seed %llu) bit for bit: max|e1| %s, max|e2| %s, %s\n",
              options.replay.c_str(), StressClassName(episode.stress), episode.index,
              static_cast<unsigned long long>(episode.seed), FormatDouble(exact.max_e1_norm).c_str(),
              FormatDouble(exact.max_e2_norm).c_str(),
              TrueErrorLeftFunnel(exact) ? "the error left the funnel" : "inside the funnel");
  // Log samples are extra integrator stops: the logged run may differ in the last digits.
  episode.scenario.log_period = 0.1;
  const DockingEpisodeResult logged = RunVerificationEpisode(episode);
  OutputFolder out = OutputFolder::Folder(options.out_dir);  // all results or none
  const std::string& dir = out.path();
  WriteFileAtomically(DockingEpisodeCsvName(dir, 0), DockingEpisodeCsv(logged, episode.scenario));
  DockingEpisodeResult summary = logged;
  summary.log = VectorLog();
  WriteFileAtomically(dir + "/summary.json",
                      DockingSummaryJson(nlohmann::ordered_json{{"replay", options.replay}}.dump(), {summary}));
  if (options.figures) WriteDockingEpisodeFigures(dir, 1, episode.scenario.lambda);
  out.Commit();
  std::printf("the logged run (a sample every 0.1 s): max|e2| %s (exact run's %s); results in %s\n",
              FormatDouble(logged.max_e2_norm).c_str(), FormatDouble(exact.max_e2_norm).c_str(),
              out.final_path().c_str());
  return 0;
}

}  // namespace

int RunSimulate(const SimulateOptions& options) {
  namespace fs = std::filesystem;
  if (!options.replay.empty()) return RunReplay(options);
  CheckEpisodeOptions(options.episodes, options.threads);
  const Episodes episodes = EpisodesFrom(options);
  const DockingDiagram& docking = episodes.docking;
  const DockingScenario& scenario = docking.scenario;
  if (scenario.log_period <= 0.0) {
    throw std::invalid_argument("safedock simulate writes trajectories: the scenario's log_period must be > 0");
  }
  OutputFolder out = OutputFolder::Folder(options.out_dir);  // all results or none
  const std::string& dir = out.path();
  std::printf("simulating %d episode(s) of %.0f s, safety filter %s, %s\n", options.episodes, scenario.horizon,
              docking.filter_name().c_str(), PolicyLabel(options).c_str());
  const auto results = RunAndWriteEpisodes(docking, options.episodes, episodes.seed_of, options.threads, dir);
  WriteFileAtomically(dir + "/summary.json",
                      DockingSummaryJson(SummaryHeader(options, scenario, docking.filter_name()).dump(), results));
  if (options.figures) WriteDockingEpisodeFigures(dir, options.episodes, scenario.lambda);
  out.Commit();
  int violations = 0;
  std::size_t interventions = 0;
  double wall = 0.0, ret = 0.0;
  for (const auto& r : results) {
    violations += r.violated;
    interventions += r.onsets.size();
    wall += r.wall_time_s;
    ret += r.episode_return;
  }
  const double n = static_cast<double>(results.size());
  std::printf("mean return %.3f, %d violation(s), %zu intervention(s) in %d episode(s); %.1f ms per episode\n",
              ret / n, violations, interventions, options.episodes, 1e3 * wall / n);
  if (docking.clearance_monitor != nullptr) {
    int collisions = 0;
    double closest = std::numeric_limits<double>::infinity();
    for (const auto& r : results) {
      collisions += r.collided;
      closest = std::min(closest, r.min_target_distance);
    }
    std::printf("planned scene: %d collision(s) in %d episode(s), smallest distance to the target %.4f m "
                "(at every integrator step, at most %g s apart)\n",
                collisions, options.episodes, closest, scenario.integrator.max_step);
  }
  std::printf("results in %s: episode_NNN.csv summary.json%s\n", out.final_path().c_str(),
              options.figures ? " arm_tracking.png e2_norm.png" : "");
  return 0;
}

int RunGraph(const std::string& config, const std::string& funnel, const std::string& filter) {
  const DockingScenario scenario = ScenarioFrom(config, funnel, filter);
  const DockingDiagram docking = MakeDockingDiagram(scenario, std::make_shared<ZeroPolicy>(18, 9));
  std::cout << docking.diagram->GetGraphvizString();
  return 0;
}

int RunConfig() {
  std::cout << DockingScenarioToYaml(DockingScenario());
  return 0;
}

namespace {

void AddOpenLoopCommand(CommandRegistry& registry, CLI::App* simulate) {
  auto o = std::make_shared<OpenLoopOptions>();
  CLI::App* cmd = simulate->add_subcommand("open-loop", "Simulate the plant under a piecewise-constant input");
  cmd->add_option("--input", o->input_csv, "CSV with header t,u1,...,u9; each row holds until the next")->required();
  cmd->add_option("--t-final", o->t_final, "Final time [s], after the last input time")->required();
  cmd->add_option("--out", o->out_csv, "Trajectory CSV to write")->required()->check(kOutPath);
  ShowDefault(cmd->add_option("--initial-state", o->initial_state,
                              "CSV file (header x,...,theta2_dot and one row) or 18 comma-separated numbers"),
              "all 18 zero");
  cmd->add_option("--integrator", o->integrator, "cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5")
      ->capture_default_str()
      ->check(kIntegrator);
  cmd->add_option("--rtol", o->rtol, "Relative tolerance")->capture_default_str();
  cmd->add_option("--atol", o->atol, "Absolute tolerance")->capture_default_str();
  registry.Add(cmd, [o](const MpiSession&) { return RunOpenLoop(*o); });
}

void AddGraphAndConfigCommands(CommandRegistry& registry) {
  auto graph_options = std::make_shared<std::array<std::string, 3>>();  // config, funnel, filter
  CLI::App* graph = registry.app().add_subcommand("graph", "Print the docking diagram as GraphViz (dot) text");
  ShowDefault(graph->add_option("--config", (*graph_options)[0], "Scenario YAML"), "the paper's, see `safedock config`");
  ShowDefault(graph->add_option("--funnel", (*graph_options)[1], "on or off"), "the scenario's");
  ShowDefault(graph->add_option("--filter", (*graph_options)[2], FilterOptionHelp()),
              "the scenario's");
  registry.Add(graph, [graph_options](const MpiSession&) {
    return RunGraph((*graph_options)[0], (*graph_options)[1], (*graph_options)[2]);
  });
  CLI::App* config = registry.app().add_subcommand("config", "Print the built-in scenario (the paper's values) as YAML");
  registry.Add(config, [](const MpiSession&) { return RunConfig(); });
}

}  // namespace

void AddSimulateCommands(CommandRegistry& registry) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd =
      registry.app().add_subcommand("simulate", "Simulate the guarded docking loop (or, with open-loop, the bare plant)");
  cmd->require_subcommand(0, 1);
  ShowDefault(cmd->add_option("--config", o->config, "Scenario YAML"), "the paper's, see `safedock config`");
  cmd->add_option("--policy", o->policy, "zero, random or a `safedock train` checkpoint")->capture_default_str();
  cmd->add_flag("--deterministic", o->deterministic,
                "A checkpoint's policy acts with its mean (default: it samples, as training evaluates)");
  ShowDefault(cmd->add_option("--funnel", o->funnel, "on or off"), "the scenario's");
  ShowDefault(cmd->add_option("--filter", o->filter, FilterOptionHelp()), "the scenario's");
  cmd->add_option("--episodes", o->episodes, "Number of episodes")->capture_default_str();
  AddThreadsOption(cmd, &o->threads, "Episodes run in parallel");
  ShowDefault(cmd->add_option("--seed", o->seed,
                              "zero/random: episode k uses seed + k; a checkpoint: the action noise seed")
                  ->check(kSeed),
              "0; a checkpoint: its training's evaluation seed");
  cmd->add_option("--out", o->out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  cmd->add_option("--replay", o->replay,
                  "A `safedock verify` worst-episode folder: run it again, check it bit for bit, write its "
                  "trajectory (--config, --policy, --filter, --episodes and --seed do not apply)");
  registry.Add(cmd, [o](const MpiSession&) { return RunSimulate(*o); });
  AddOpenLoopCommand(registry, cmd);
  AddGraphAndConfigCommands(registry);
}

}  // namespace safedock::apps
