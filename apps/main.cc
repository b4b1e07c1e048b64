// The `safedock` command. Parses the command line (CLI11) and calls one command.
#include <exception>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "demo_command.h"
#include "high_gain_command.h"
#include "learning_commands.h"
#include "mpi_session.h"
#include "open_loop.h"
#include "plan_command.h"
#include "simulate_command.h"
#include "verify_command.h"
#include "version.h"

namespace {

// CLI11 reads "-1" into a std::uint64_t as 2^64 - 1: a seed with a sign is refused.
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      const auto first = text.find_first_not_of(" \t");
      if (first != std::string::npos && (text[first] == '-' || text[first] == '+')) {
        return "a seed is an integer 0 ... 18446744073709551615 without a sign, got '" + text + "'";
      }
      return "";
    },
    "SEED");

// An empty --out is refused: DIR/file would then be /file, in the file-system root.
const CLI::Validator kOutPath(
    [](std::string& text) -> std::string {
      return text.empty() ? "an empty path is refused, expected the name of a file or folder" : "";
    },
    "PATH");

// Refuses a command that does not spread over ranks when this process is one of several:
// every rank would run it whole and write the same files.
void RequireOneProcess(const safedock::apps::MpiSession& session, const std::string& command) {
  if (session.size() > 1) {
    throw std::invalid_argument("safedock " + command + " runs as one process, not on " +
                                std::to_string(session.size()) +
                                " MPI ranks (only train, verify and experiment spread over ranks)");
  }
}

// Prints an error of a command. One process: "safedock: error: ..." and exit code 1.
// Several: "safedock: error (rank R of N): ..." and MPI_Abort, so that the other ranks
// end too instead of waiting in a collective for this one.
int Fail(const safedock::apps::MpiSession& session, const std::exception& e) {
  if (session.size() == 1) {
    std::cerr << "safedock: error: " << e.what() << "\n";
    return 1;
  }
  // One write: piecewise writes of an unbuffered stream interleave with the other ranks' output.
  const std::string line = "safedock: error (rank " + std::to_string(session.rank()) + " of " +
                           std::to_string(session.size()) + "): " + e.what() + "\n";
  std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
  std::cerr.flush();
  session.Abort(1);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace safedock::apps;
  std::unique_ptr<MpiSession> session_owner;
  try {
    session_owner = std::make_unique<MpiSession>(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "safedock: error: " << e.what() << "\n";
    return 1;
  }
  const MpiSession& session = *session_owner;
  CLI::App app{"safedock: Drake-style block diagrams for safe learning of satellite docking manoeuvres"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText(), "Print the version and the build options, then exit");

  DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "Run the built-in default scenario (arm manoeuvre of the free-floating satellite)");
  demo_cmd->add_option("--out", demo.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  demo_cmd->add_option("--integrator", demo.integrator, "cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5")->capture_default_str();

  SimulateOptions sim;
  auto* simulate = app.add_subcommand("simulate", "Simulate the guarded docking loop (or, with open-loop, the bare plant)");
  simulate->require_subcommand(0, 1);
  simulate->add_option("--config", sim.config, "Scenario YAML (default: the seed's, see `safedock config`)");
  simulate->add_option("--policy", sim.policy, "zero, random or a `safedock train` checkpoint")->capture_default_str();
  simulate->add_flag("--deterministic", sim.deterministic,
                     "A checkpoint's policy acts with its mean (default: it samples, as training evaluates)");
  simulate->add_option("--funnel", sim.funnel, "on or off (default: the scenario's)");
  simulate->add_option("--filter", sim.filter, "dwell_time_funnel, funnel, cbf or none (default: the scenario's)");
  simulate->add_option("--episodes", sim.episodes, "Number of episodes")->capture_default_str();
  simulate->add_option("--threads", sim.threads, "Episodes run in parallel")->capture_default_str();
  simulate->add_option("--seed", sim.seed, "zero/random: episode k uses seed + k (default 0); a checkpoint: the action noise seed (default: its training's evaluation seed)")->check(kSeed);
  simulate->add_option("--out", sim.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  simulate->add_option("--replay", sim.replay,
                       "A `safedock verify` worst-episode folder: run it again, check it bit for bit, write its "
                       "trajectory (--config, --policy, --filter, --episodes and --seed do not apply)");
  OpenLoopOptions open_loop;
  auto* open_loop_cmd = simulate->add_subcommand("open-loop", "Simulate the plant under a piecewise-constant input");
  open_loop_cmd->add_option("--input", open_loop.input_csv, "CSV with header t,u1,...,u9; each row holds until the next")
      ->required();
  open_loop_cmd->add_option("--t-final", open_loop.t_final, "Final time [s], after the last input time")->required();
  open_loop_cmd->add_option("--out", open_loop.out_csv, "Trajectory CSV to write")->required()->check(kOutPath);
  open_loop_cmd->add_option("--initial-state", open_loop.initial_state,
                            "CSV file (header x,...,theta2_dot and one row) or 18 comma-separated numbers; default 0");
  open_loop_cmd->add_option("--integrator", open_loop.integrator, "cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5")
      ->capture_default_str();
  open_loop_cmd->add_option("--rtol", open_loop.rtol, "Relative tolerance")->capture_default_str();
  open_loop_cmd->add_option("--atol", open_loop.atol, "Absolute tolerance")->capture_default_str();

  std::string graph_config, graph_funnel, graph_filter;
  auto* graph = app.add_subcommand("graph", "Print the docking diagram as GraphViz (dot) text");
  graph->add_option("--config", graph_config, "Scenario YAML (default: the seed's)");
  graph->add_option("--funnel", graph_funnel, "on or off (default: the scenario's)");
  graph->add_option("--filter", graph_filter, "dwell_time_funnel, funnel, cbf or none (default: the scenario's)");
  auto* config = app.add_subcommand("config", "Print the built-in scenario (the seed's values) as YAML");

  int points = 11;
  auto* high_gain = app.add_subcommand("check-high-gain", "Check the high-gain property on the seed's grid");
  high_gain->add_option("--points", points, "Grid points per axis (>= 2)")->capture_default_str();

  PlanOptions plan;
  auto* plan_cmd = app.add_subcommand("plan", "Plan a collision-free, certified docking reference (OMPL, Ipopt, FCL)");
  plan_cmd->add_option("--scene", plan.scene, "Scene YAML (default: the built-in docking scene)");
  plan_cmd->add_option("--goal", plan.goal, "Goal joint angles theta1 psi1 theta2 [rad] (default: IK of the grasp)")
      ->expected(3);
  plan_cmd->add_option("--duration", plan.duration, "Reference duration [s]")->capture_default_str();
  plan_cmd->add_option("--planner", plan.planner, "rrtconnect, rrtstar, bitstar or prmstar")->capture_default_str();
  plan_cmd->add_option("--seed", plan.seed, "OMPL seed")->capture_default_str()->check(kSeed);
  plan_cmd->add_option("--time-limit", plan.time_limit, "Planning time limit [s]")->capture_default_str();
  plan_cmd->add_option("--iterations", plan.iterations,
                       "Planner iteration budget: the same seed then gives the same path on any machine, if the "
                       "time limit does not end the search first (0: plan until the time limit)")
      ->capture_default_str();
  plan_cmd->add_option("--phi", plan.phi, "Constant funnel phi the reference is certified for")->capture_default_str();
  plan_cmd->add_flag("--shape-funnel", plan.shape_funnel,
                     "Shape a time-varying funnel from the clearance (tight near obstacles, up to --phi; wide where clear)");
  plan_cmd->add_option("--min-phi", plan.min_phi, "Widest shaped funnel: smallest phi [1/(m, rad)]")->capture_default_str();
  plan_cmd->add_option("--max-log-rate", plan.max_log_rate, "Shaped funnel: bound on |phi'|/phi [1/s]")->capture_default_str();
  plan_cmd->add_option("--knot-spacing", plan.knot_spacing, "Shaped funnel: knot spacing [s]")->capture_default_str();
  plan_cmd->add_option("--bound", plan.bound, "Certificate's displacement bound: local (Jacobian over the tube) or global")
      ->capture_default_str();
  plan_cmd->add_option("--scenario", plan.scenario, "Docking scenario YAML whose funnel and horizon to certify for");
  plan_cmd->add_option("--out", plan.out, "Reference YAML to write (REF.csv and PNG figures beside it)")->required()->check(kOutPath);
  TrainOptions train;
  auto* train_cmd = app.add_subcommand("train", "Train a PPO policy on the docking task (one run)");
  auto add_train_options = [&](CLI::App* cmd, const char* default_out) {
    train.out_dir = default_out;
    cmd->add_option("--config", train.config, "Training config YAML (default: the seed's settings)");
    cmd->add_option("--scenario", train.scenario,
                    "Scenario YAML to train on, replacing the config's (e.g. safedock plan's REF.scenario.yaml)");
    cmd->add_option("--iterations", train.iterations, "PPO iterations (overrides the config)");
    cmd->add_option("--seed", train.seed, "Seed of networks, rollouts and evaluations (overrides the config)")->check(kSeed);
    cmd->add_option("--out", train.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
    cmd->add_option("--threads", train.threads, "Threads stepping the environments")->capture_default_str();
  };
  add_train_options(train_cmd, "results/train");
  train_cmd->add_option("--funnel", train.funnel, "on or off (overrides the scenario)");
  train_cmd->add_option("--resume", train.resume, "Checkpoint to continue from (same config; --iterations may grow)");
  TrainOptions experiment_options;
  auto* experiment = app.add_subcommand(
      "experiment", "Train with and without the funnel from the same seed; write DIR/report.md with the seed's figures");
  experiment->add_option("--config", experiment_options.config, "Training config YAML (default: the seed's settings)");
  experiment->add_option("--scenario", experiment_options.scenario,
                         "Scenario YAML both arms train on, replacing the config's (e.g. safedock plan's "
                         "REF.scenario.yaml; a planned scene adds collisions and distances to the report)");
  experiment->add_option("--iterations", experiment_options.iterations, "PPO iterations per run (overrides the config)");
  experiment->add_option("--seed", experiment_options.seed, "First training seed (overrides the config)")->check(kSeed);
  experiment->add_option("--seeds", experiment_options.seeds,
                         "Training seeds per arm: seed, seed + 1, ... (figures show mean and min-max band)")
      ->capture_default_str();
  experiment_options.out_dir = "results/experiment";
  experiment->add_option("--out", experiment_options.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  experiment->add_option("--threads", experiment_options.threads, "Threads stepping the environments")
      ->capture_default_str();
  EvaluateOptions evaluate;
  auto* evaluate_cmd = app.add_subcommand("evaluate", "Run a trained policy; write trajectories and summary.json");
  evaluate_cmd->add_option("--policy", evaluate.policy, "Checkpoint (a train run's checkpoints/*.ckpt)")->required();
  evaluate_cmd->add_option("--funnel", evaluate.funnel, "on or off (default: as trained)");
  evaluate_cmd->add_option("--filter", evaluate.filter, "dwell_time_funnel, funnel, cbf or none (default: as trained)");
  evaluate_cmd->add_option("--config", evaluate.config, "Scenario YAML (default: the training scenario)");
  evaluate_cmd->add_flag("--deterministic", evaluate.deterministic,
                         "Act with the policy's mean (default: sample, as training evaluates)");
  evaluate_cmd->add_option("--seed", evaluate.seed, "Seed of the action noise (default: the training's evaluation seed)")->check(kSeed);
  evaluate_cmd->add_option("--episodes", evaluate.episodes, "Number of episodes")->capture_default_str();
  evaluate_cmd->add_option("--threads", evaluate.threads, "Threads")->capture_default_str();
  evaluate_cmd->add_option("--out", evaluate.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  VerifyOptions verify;
  auto* verify_cmd = app.add_subcommand(
      "verify", "Run the guarded loop under stress (random, adversaries, model mismatch, saturation, noise); write a report");
  verify_cmd->add_option("--config", verify.config, "Scenario YAML (default: the seed's)");
  verify_cmd->add_option("--filter", verify.filter, "dwell_time_funnel, funnel, cbf or none (default: the scenario's)");
  verify_cmd->add_option("--classes", verify.classes,
                         "Comma-separated: random, greedy, search, mismatch, saturation, noise; adversarial = greedy,search")
      ->capture_default_str();
  verify_cmd->add_option("--episodes", verify.episodes, "Episodes per class")->capture_default_str();
  verify_cmd->add_option("--threads", verify.threads, "Episodes run in parallel")->capture_default_str();
  verify_cmd->add_option("--seed", verify.seed, "Every episode's seed derives from it")->capture_default_str()->check(kSeed);
  verify_cmd->add_option("--out", verify.out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  auto* validate = app.add_subcommand("validate", "Validate the learning code against published results");
  validate->require_subcommand(1);
  std::string pendulum_out = "results/validate-pendulum";
  std::uint64_t pendulum_seed = 0;
  long pendulum_steps = 102400;
  int pendulum_threads = 2;
  auto* pendulum = validate->add_subcommand(
      "pendulum", "PPO on Gymnasium's Pendulum-v1 against rl-baselines3-zoo (-172 +- 104 after 100k steps)");
  pendulum->add_option("--out", pendulum_out, "Folder for the results")->capture_default_str()->check(kOutPath);
  pendulum->add_option("--seed", pendulum_seed, "Seed")->capture_default_str()->check(kSeed);
  pendulum->add_option("--steps", pendulum_steps, "Environment steps (rounded up to 4096)")->capture_default_str();
  pendulum->add_option("--threads", pendulum_threads, "Threads")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the usage error (or the help, rank 0 only); every error exits 1, as documented.
    if (!session.is_root()) return e.get_exit_code() == 0 ? 0 : 1;
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    if (!*verify_cmd && !*experiment && !*train_cmd) RequireOneProcess(session, app.get_subcommands().front()->get_name());
    if (*demo_cmd) return RunDemo(demo);
    if (*open_loop_cmd) return RunOpenLoop(open_loop);
    if (*simulate) return RunSimulate(sim);
    if (*graph) return RunGraph(graph_config, graph_funnel, graph_filter);
    if (*config) return RunConfig();
    if (*high_gain) return RunCheckHighGain(points);
    if (*train_cmd) return RunTrain(train, session);
    if (*experiment) return RunExperiment(experiment_options, session);
    if (*evaluate_cmd) return RunEvaluate(evaluate);
    if (*pendulum) return RunValidatePendulum(pendulum_out, pendulum_seed, pendulum_steps, pendulum_threads);
    if (*plan_cmd) return RunPlan(plan);
    if (*verify_cmd) return RunVerify(verify, session);
  } catch (const std::exception& e) {
    return Fail(session, e);
  }
  return 0;
}
