// The conventions every command of `safedock` follows, run as a user runs it: exit
// codes (0 success, 1 error, 2 usage error, 3 negative result on stderr), defaults in
// --help, --threads from the cores available, non-regular input files refused, JSON
// that parses whatever the paths hold.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "safedock/common/available_cores.h"
#include "safedock/learning/rl/checkpoint.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_folder.h"

namespace {

namespace fs = std::filesystem;
using safedock::testing::CliStreams;
using safedock::testing::ReadAll;
using safedock::testing::RunCliStreams;
using safedock::testing::TempFolder;

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A shell word for `path` (single quotes; the test paths hold no quote).
std::string Quoted(const fs::path& path) { return "'" + path.string() + "'"; }

// Two environments x 60 steps, small networks: a training run of a second or two.
const char* kTinyConfig =
    "iterations: 1\nnum_environments: 2\nsteps_per_environment: 60\nhidden: [8, 8]\nnum_epochs: 2\n"
    "minibatch_size: 60\nevaluate_every: 1\nevaluation_episodes: 2\ncheckpoint_every: 1\nseed: 3\n";

TEST_CASE("exit codes: a usage error exits 2 with the reason on stderr, --help and --version exit 0") {
  TempFolder tmp("cli_usage");
  const std::string out = " --out " + (tmp.path / "o").string();
  const std::pair<std::string, std::string> cases[] = {
      {"frobnicate", "Run with --help"},                                   // an unknown command
      {"simulate --bogus" + out, "--bogus"},                               // an unknown option
      {"simulate --episodes abc" + out, "--episodes"},                     // not a number (CLI11)
      {"simulate --episodes 0" + out, "--episodes must be >= 1, got 0"},   // out of range (the command)
      {"simulate --threads 0" + out, "--threads: must be an integer >= 1, got '0'"},  // out of range (CLI11)
      {"simulate --funnel off --filter cbf" + out, "--funnel off contradicts --filter cbf"},
      {"demo --integrator euler" + out, "euler"},
      {"verify --classes random,adversary" + out, "--classes"},
      {"verify --episodes 0" + out, "episodes"},
      {"check-high-gain --points 1", "--points 1 is out of range"},
      {"train --iterations 0" + out, "--iterations 0 is out of range"},
      {"experiment --seeds 0" + out, "--seeds must be in [1, 100], got 0"},
      {"evaluate" + out, "--policy"},  // a required option missing
      {"simulate --seed -3" + out, "without a sign, got '-3'"},
      {"validate pendulum --steps 10" + out, "--steps 10 is out of range"},
      {"simulate open-loop --t-final 4 --input /nonexistent.csv --initial-state 1,2,3" + out, "got 3 values, expected 18"},
  };
  for (const auto& [args, reason] : cases) {
    const CliStreams run = RunCliStreams(args);
    INFO(args << "\nstdout: " << run.out << "\nstderr: " << run.err);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains(reason));
  }
  CHECK(fs::is_empty(tmp.path));
  for (const std::string args : {"--help", "simulate --help", "validate pendulum --help", "--version"}) {
    const CliStreams run = RunCliStreams(args);
    INFO(args << ": " << run.err);
    CHECK(run.exit_code == 0);
    CHECK_FALSE(run.out.empty());
  }
}

// The option lines of `safedock <command> --help`: "  --name ..." up to the description.
std::vector<std::string> OptionLines(const std::string& help) {
  std::vector<std::string> lines;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  --", 0) == 0 && line.rfind("  --help", 0) != 0) lines.push_back(line);
  }
  return lines;
}

TEST_CASE("every command's --help shows the default of every option that has one") {
  const CliStreams experiment = RunCliStreams("experiment --help");
  REQUIRE(experiment.exit_code == 0);
  CHECK_THAT(experiment.out, Catch::Contains("500"));  // the paper's 500 iterations
  // Options without a default: flags, required options, and those naming something to start from.
  const std::vector<std::string> none = {"--deterministic", "--shape-funnel", "--resume", "--replay", "REQUIRED"};
  for (const std::string command : {"demo", "simulate", "simulate open-loop", "graph", "check-high-gain", "train",
                                    "experiment", "evaluate", "validate pendulum", "verify", "plan"}) {
    const CliStreams run = RunCliStreams(command + " --help");
    INFO(command << ": " << run.out << run.err);
    REQUIRE(run.exit_code == 0);
    const std::vector<std::string> lines = OptionLines(run.out);
    CHECK(lines.size() >= 1);
    for (const std::string& line : lines) {
      bool exempt = false;
      for (const std::string& word : none) exempt |= line.find(word) != std::string::npos;
      INFO(line);
      if (!exempt) CHECK(line.find('=') != std::string::npos);  // CLI11 shows a default as TYPE=VALUE
    }
  }
}

TEST_CASE("the --threads default is the cores available, divided among the node's MPI ranks") {
  const int cores = safedock::AvailableCores();
  for (const std::string command : {"simulate", "evaluate", "train", "experiment", "verify", "validate pendulum"}) {
    const CliStreams run = RunCliStreams(command + " --help");
    INFO(command << ": " << run.out);
    CHECK_THAT(run.out, Catch::Contains("--threads INT:N >= 1=" + std::to_string(cores) + " "));
  }
  // One core allowed (its affinity mask): one thread.
  const CliStreams one = RunCliStreams("verify --help", "taskset -c 0");
  CHECK_THAT(one.out, Catch::Contains("--threads INT:N >= 1=1 "));
  // Under mpirun, the node's cores are shared by its ranks.
  const CliStreams ranks = RunCliStreams("verify --help", "env OMPI_COMM_WORLD_LOCAL_SIZE=2 OMPI_COMM_WORLD_SIZE=1");
  INFO(ranks.err);
  CHECK_THAT(ranks.out, Catch::Contains("--threads INT:N >= 1=" + std::to_string(std::max(1, cores / 2)) + " "));
}

TEST_CASE("a FIFO, a device or a directory given as an input file is refused, naming the path") {
  TempFolder tmp("cli_fifo");
  const fs::path fifo = tmp.path / "pipe.yaml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  Write(tmp.path / "with_reference.yaml", "reference: " + fifo.string() + "\n");
  Write(tmp.path / "with_scenario.yaml", std::string(kTinyConfig) + "scenario: " + fifo.string() + "\n");
  const std::string out = " --out " + (tmp.path / "o").string();
  const std::string f = fifo.string();
  const std::pair<std::string, std::string> cases[] = {
      {"simulate --config " + f + out, "scenario file '" + f + "' is a FIFO (named pipe)"},
      {"verify --episodes 1 --config " + f + out, "scenario file '" + f + "' is a FIFO"},
      {"graph --config " + f, "scenario file '" + f + "' is a FIFO"},
      {"train --scenario " + f + out, "scenario file '" + f + "' is a FIFO"},
      {"train --config " + f + out, "training config '" + f + "' is a FIFO"},
      {"train --config " + (tmp.path / "with_scenario.yaml").string() + out, "scenario file '" + f + "' is a FIFO"},
      {"train --resume " + f + out, "checkpoint '" + f + "' is a FIFO"},
      {"evaluate --policy " + f + out, "'" + f + "' is a FIFO"},
      {"simulate --policy " + f + out, "'" + f + "' is a FIFO"},
      {"simulate --config " + (tmp.path / "with_reference.yaml").string() + out, "reference file '" + f + "' is a FIFO"},
      {"simulate open-loop --t-final 4 --input " + f + out, "CSV file '" + f + "' is a FIFO"},
      {"simulate open-loop --t-final 4 --input /dev/zero" + out, "CSV file '/dev/zero' is a device"},
#ifdef SAFEDOCK_TEST_PLANNING
      {"plan --scene " + f + " --out " + (tmp.path / "ref.yaml").string(), "scene file '" + f + "' is a FIFO"},
#endif
  };
  for (const auto& [args, message] : cases) {
    const CliStreams run = RunCliStreams(args, "timeout 60");  // 124 if it blocks
    INFO(args << "\nstdout: " << run.out << "\nstderr: " << run.err);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains("safedock: error: ") && Catch::Contains(message));
  }
  CHECK_FALSE(fs::exists(tmp.path / "o"));
}

TEST_CASE("verify exits 3 when a class the filter's contract covers is broken, and 0 when only the others are") {
  TempFolder tmp("cli_verify_exit");
  // Actuators clipped at the RL bound: the funnel law lacks authority, random actions break it.
  Write(tmp.path / "saturated.yaml", "actuators:\n  input_limit: 1\n");
  const CliStreams broken = RunCliStreams("verify --classes random --episodes 24 --threads 2 --config " +
                                          (tmp.path / "saturated.yaml").string() + " --out " +
                                          (tmp.path / "broken").string());
  INFO(broken.out << broken.err);
  CHECK(broken.exit_code == 3);
  CHECK_THAT(broken.err, Catch::Contains("the guarantee is broken in class random") && Catch::Contains("left the funnel"));
  CHECK_THAT(broken.out, !Catch::Contains("guarantee is broken"));
  CHECK(fs::exists(tmp.path / "broken" / "report.md"));  // the results are written all the same
  // Saturation outside the contract breaks too (k = 1), but the exit is 0.
  const CliStreams outside = RunCliStreams("verify --classes random,saturation --episodes 18 --threads 2 --out " +
                                           (tmp.path / "outside").string());
  INFO(outside.out << outside.err);
  CHECK(outside.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(tmp.path / "outside" / "summary.json"));
  CHECK(summary["classes"][1]["violations"].get<int>() > 0);
  CHECK(outside.err.empty());
}

TEST_CASE("validate pendulum exits 3 and says so on stderr when it misses the published bound") {
  TempFolder tmp("cli_pendulum");
  // One iteration of 4096 steps: far from trained, far outside -172 +- 104.
  const CliStreams run = RunCliStreams("validate pendulum --steps 4096 --threads 2 --out " + (tmp.path / "p").string());
  INFO(run.out << run.err);
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.err, Catch::Contains("misses the published bound") && Catch::Contains("OUTSIDE"));
  CHECK_THAT(run.out, !Catch::Contains("OUTSIDE"));
  CHECK(fs::exists(tmp.path / "p" / "pendulum_curve.csv"));
}

TEST_CASE("check-high-gain passes on the paper's grid with exit 0") {
  const CliStreams run = RunCliStreams("check-high-gain --points 3");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("positive definite everywhere on the grid"));
  CHECK(run.err.empty());
}

TEST_CASE("evaluate: a policy path with a tab gives a valid summary.json, and an empty checkpoint section is refused") {
  TempFolder tmp("cli_evaluate");
  Write(tmp.path / "tiny.yaml", kTinyConfig);
  const CliStreams train =
      RunCliStreams("train --threads 2 --config " + (tmp.path / "tiny.yaml").string() + " --out " + Quoted(tmp.path / "run"));
  INFO(train.out << train.err);
  REQUIRE(train.exit_code == 0);
  const fs::path tabbed = tmp.path / "policy\twith \"tab\".ckpt";
  fs::copy_file(tmp.path / "run" / "checkpoints" / "latest.ckpt", tabbed);
  const CliStreams eval =
      RunCliStreams("evaluate --episodes 2 --policy " + Quoted(tabbed) + " --out " + Quoted(tmp.path / "eval"));
  INFO(eval.out << eval.err);
  REQUIRE(eval.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(tmp.path / "eval" / "summary.json"));  // throws if invalid
  CHECK(summary["scenario"]["policy"] == tabbed.string());
  CHECK(summary["episodes"].size() == 2);
  CHECK(summary["aggregate"]["episodes"] == 2);

  // The same checkpoint with its scenario section, then its config section, emptied.
  const auto original = safedock::rl::Checkpoint::Load((tmp.path / "run" / "checkpoints" / "latest.ckpt").string());
  for (const std::string emptied : {"scenario", "config"}) {
    safedock::rl::Checkpoint copy(original.kind());
    for (const std::string& name : original.SectionNames()) {
      copy.Add(name, name == emptied ? std::string("# nothing\n") : original.Get(name));
    }
    const fs::path path = tmp.path / ("empty_" + emptied + ".ckpt");
    copy.Save(path.string());
    const CliStreams refused =
        RunCliStreams("evaluate --episodes 1 --policy " + path.string() + " --out " + (tmp.path / "x").string());
    INFO(refused.out << refused.err);
    CHECK(refused.exit_code == 1);
    CHECK_THAT(refused.err, Catch::Contains("section '" + emptied + "' is empty") && Catch::Contains(path.string()));
    CHECK_FALSE(fs::exists(tmp.path / "x"));
  }
}

#ifdef SAFEDOCK_TEST_PLANNING
TEST_CASE("plan: --out into a folder that does not exist yet works") {
  TempFolder tmp("cli_plan_out");
  const fs::path out = tmp.path / "new" / "deeper" / "ref.yaml";
  const CliStreams run = RunCliStreams("plan --seed 3 --out " + out.string());
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK(fs::exists(out));
  CHECK(fs::exists(tmp.path / "new" / "deeper" / "ref.scenario.yaml"));
}

TEST_CASE("plan: a warning goes to stderr, the plan's lines to stdout") {
  TempFolder tmp("cli_plan_budget");
  // A budget the time limit ends first: the path then depends on the machine's speed.
  const CliStreams run = RunCliStreams("plan --planner rrtstar --iterations 1000000 --time-limit 0.3 --seed 3 --out " +
                                       (tmp.path / "ref.yaml").string());
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("safedock: warning: the time limit (0.3 s) ended the search"));
  CHECK_THAT(run.out, !Catch::Contains("warning") && Catch::Contains("certificate"));
}

TEST_CASE("plan: absurd joint bounds are refused with the key and the range, and the time limit holds end to end") {
  TempFolder tmp("cli_plan_bounds");
  Write(tmp.path / "wide.yaml", "chaser:\n  joint_lower: [-3.14, -3.14, -3.14]\n  joint_upper: [2147483648, 3.14, 3.14]\n");
  const auto start = std::chrono::steady_clock::now();
  const CliStreams wide = RunCliStreams("plan --time-limit 0.5 --scene " + (tmp.path / "wide.yaml").string() +
                                        " --out " + (tmp.path / "ref.yaml").string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(wide.out << wide.err);
  CHECK(wide.exit_code == 1);
  CHECK_THAT(wide.err, Catch::Contains("wide.yaml:3: chaser.joint_upper[0] = 2147483648 rad is out of range") &&
                           Catch::Contains("<= 12.566370614359172"));
  CHECK(seconds < 10.0);
  // Within the range, planning to the time limit ends with it: the whole command stays within seconds.
  Write(tmp.path / "turns.yaml", "chaser:\n  joint_lower: [-12, -12, -12]\n  joint_upper: [12, 12, 12]\n");
  const auto begin = std::chrono::steady_clock::now();
  const CliStreams turns = RunCliStreams("plan --planner rrtstar --time-limit 0.5 --scene " +
                                         (tmp.path / "turns.yaml").string() + " --out " + (tmp.path / "t.yaml").string());
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  INFO(turns.out << turns.err);
  CHECK(turns.exit_code != 2);
  CHECK(elapsed < 30.0);
}
#endif

}  // namespace
