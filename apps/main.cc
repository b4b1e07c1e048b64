// The `safedock` command. Parses the command line (CLI11) and calls one command.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "demo_command.h"
#include "high_gain_command.h"
#include "open_loop.h"
#include "simulate_command.h"

int main(int argc, char** argv) {
  using namespace safedock::apps;
  CLI::App app{"safedock: Drake-style block diagrams for safe learning of satellite docking manoeuvres"};
  app.require_subcommand(1);

  DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "Run the built-in default scenario (arm manoeuvre of the free-floating satellite)");
  demo_cmd->add_option("--out", demo.out_dir, "Folder for the results")->capture_default_str();
  demo_cmd->add_option("--integrator", demo.integrator, "cvode-bdf, cvode-adams, arkode-erk or rk4")->capture_default_str();

  SimulateOptions sim;
  auto* simulate = app.add_subcommand("simulate", "Simulate the guarded docking loop (or, with open-loop, the bare plant)");
  simulate->require_subcommand(0, 1);
  simulate->add_option("--config", sim.config, "Scenario YAML (default: the seed's, see `safedock config`)");
  simulate->add_option("--policy", sim.policy, "zero or random")->capture_default_str();
  simulate->add_option("--funnel", sim.funnel, "on or off")->capture_default_str();
  simulate->add_option("--episodes", sim.episodes, "Number of episodes")->capture_default_str();
  simulate->add_option("--seed", sim.seed, "Seed of the first episode (episode k uses seed + k)")->capture_default_str();
  simulate->add_option("--out", sim.out_dir, "Folder for the results")->capture_default_str();
  OpenLoopOptions open_loop;
  auto* open_loop_cmd = simulate->add_subcommand("open-loop", "Simulate the plant under a piecewise-constant input");
  open_loop_cmd->add_option("--input", open_loop.input_csv, "CSV with header t,u1,...,u9; each row holds until the next")
      ->required();
  open_loop_cmd->add_option("--t-final", open_loop.t_final, "Final time [s], after the last input time")->required();
  open_loop_cmd->add_option("--out", open_loop.out_csv, "Trajectory CSV to write")->required();
  open_loop_cmd->add_option("--initial-state", open_loop.initial_state,
                            "CSV file (header x,...,theta2_dot and one row) or 18 comma-separated numbers; default 0");
  open_loop_cmd->add_option("--integrator", open_loop.integrator, "cvode-bdf, cvode-adams, arkode-erk or rk4")
      ->capture_default_str();
  open_loop_cmd->add_option("--rtol", open_loop.rtol, "Relative tolerance")->capture_default_str();
  open_loop_cmd->add_option("--atol", open_loop.atol, "Absolute tolerance")->capture_default_str();

  std::string graph_config, graph_funnel = "on";
  auto* graph = app.add_subcommand("graph", "Print the docking diagram as GraphViz (dot) text");
  graph->add_option("--config", graph_config, "Scenario YAML (default: the seed's)");
  graph->add_option("--funnel", graph_funnel, "on or off")->capture_default_str();
  auto* config = app.add_subcommand("config", "Print the built-in scenario (the seed's values) as YAML");

  int points = 11;
  auto* high_gain = app.add_subcommand("check-high-gain", "Check the high-gain property on the seed's grid");
  high_gain->add_option("--points", points, "Grid points per axis (>= 2)")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*demo_cmd) return RunDemo(demo);
    if (*open_loop_cmd) return RunOpenLoop(open_loop);
    if (*simulate) return RunSimulate(sim);
    if (*graph) return RunGraph(graph_config, graph_funnel);
    if (*config) return RunConfig();
    if (*high_gain) return RunCheckHighGain(points);
  } catch (const std::exception& e) {
    std::cerr << "safedock: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
