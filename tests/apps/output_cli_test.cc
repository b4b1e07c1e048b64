// The commands' output folders, run as processes: all results or none (OutputFolder),
// a folder in use refused (OutputLock), write errors named with the path and reason.
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/common/output_folder.h"
#include "safedock/common/output_lock.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::RunCli;
using testing::RunCliWith;

struct TempFolder : testing::TempFolder {
  TempFolder() : testing::TempFolder("safedock_output_cli_test") {}
};

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Writes beyond 16 KiB fail with EFBIG ("File too large"), as a full disk fails with ENOSPC.
const char* kSmallFileLimit = "trap '' XFSZ; ulimit -f 32;";
// No gnuplot: a command fails at its first figure, after its data files are written.
const char* kNoGnuplot = "env PATH=/nonexistent";

const char* kTinyConfig =
    "iterations: 1\nnum_environments: 2\nsteps_per_environment: 60\nhidden: [8, 8]\nnum_epochs: 2\n"
    "minibatch_size: 60\nevaluate_every: 1\nevaluation_episodes: 3\ncheckpoint_every: 1\nseed: 7\n";

TEST_CASE("demo: a bad integrator name leaves no output folder, no temporary sibling and no lock file") {
  TempFolder dir;
  const CliRun run = RunCli("demo --integrator euler --out " + (dir.path / "results" / "demo").string());
  INFO(run.output);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("euler"));
  CHECK(Entries(dir.path).empty());
}

TEST_CASE("simulate: a failure after some results were written leaves the earlier results as they were") {
  TempFolder dir;
  const std::string out = (dir.path / "sim").string();
  const CliRun first = RunCli("simulate --episodes 1 --out " + out);
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK(Entries(out) == std::vector<std::string>{OutputFolder::kMarker, "arm_tracking.png", "e2_norm.png",
                                                 "episode_000.csv", "summary.json"});
  const std::string summary = testing::ReadAll(out + "/summary.json");
  // Two episodes written, then the figures fail: nothing of this run appears.
  const CliRun failed = RunCliWith(kNoGnuplot, "simulate --episodes 2 --out " + out);
  INFO(failed.output);
  CHECK(failed.exit_code == 1);
  CHECK_THAT(failed.output, Catch::Contains("gnuplot was not found"));
  CHECK(Entries(dir.path) == std::vector<std::string>{"sim"});
  CHECK_FALSE(fs::exists(out + "/episode_001.csv"));
  CHECK(testing::ReadAll(out + "/summary.json") == summary);
  // Success replaces the folder whole.
  const CliRun second = RunCli("simulate --episodes 2 --out " + out);
  REQUIRE(second.exit_code == 0);
  CHECK(fs::exists(out + "/episode_001.csv"));
  CHECK(Entries(dir.path) == std::vector<std::string>{"sim"});
}

TEST_CASE("demo and simulate: a file that cannot be written names its path and the reason, and nothing is left") {
  TempFolder dir;
  const std::string reason = std::string("': ") + std::strerror(EFBIG);
  const CliRun demo = RunCliWith(kSmallFileLimit, "demo --out " + (dir.path / "demo").string());
  INFO(demo.output);
  CHECK(demo.exit_code == 1);
  CHECK_THAT(demo.output, Catch::Contains("safedock: error: cannot write '" + (dir.path / "demo").string() + ".tmp.") &&
                              Catch::Contains("/trajectory.csv" + reason));
  const CliRun sim = RunCliWith(kSmallFileLimit, "simulate --episodes 1 --out " + (dir.path / "sim").string());
  INFO(sim.output);
  CHECK(sim.exit_code == 1);
  CHECK_THAT(sim.output, Catch::Contains("/episode_000.csv" + reason));
  CHECK(Entries(dir.path).empty());
}

TEST_CASE("validate pendulum: a figure gnuplot could not write whole fails the command, and nothing is left") {
  TempFolder dir;
  const std::string out = (dir.path / "pendulum").string();
  // pendulum_curve.csv fits in 16 KiB, its figure does not; gnuplot itself exits 0.
  const CliRun run = RunCliWith(kSmallFileLimit, "validate pendulum --steps 4096 --out " + out);
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("safedock: error: gnuplot did not write the whole figure '" + out + ".tmp.") &&
                             Catch::Contains("/pendulum_curve.png' while drawing the Pendulum curve (16384 bytes "
                                             "without a PNG end): is the disk full?"));
  CHECK(Entries(dir.path).empty());
  const CliRun whole = RunCli("validate pendulum --steps 4096 --out " + out);  // without the limit: the figure
  CHECK(whole.exit_code != 1);
  CHECK(fs::file_size(out + "/pendulum_curve.png") > 16384);
}

TEST_CASE("simulate: a folder that does not hold safedock results is refused before any work, untouched") {
  TempFolder dir;
  const fs::path run = dir.path / "training";
  fs::create_directories(run / "checkpoints");
  std::ofstream(run / "checkpoints" / "latest.ckpt") << "weeks of training";
  const CliRun sim = RunCli("simulate --episodes 1 --out " + run.string());
  CHECK(sim.exit_code == 1);
  CHECK_THAT(sim.output, Catch::Contains("safedock: error: '" + run.string() +
                                         "' exists and does not hold safedock results (no .safedock-results file)"));
  CHECK_THAT(sim.output, !Catch::Contains("simulating"));
  CHECK(Entries(run) == std::vector<std::string>{"checkpoints"});
  CHECK(testing::ReadAll(run / "checkpoints" / "latest.ckpt") == "weeks of training");
}

TEST_CASE("Every command writing a folder refuses one in use, naming the folder and the pid holding it") {
  TempFolder dir;
  std::ofstream(dir.path / "tiny.yaml") << kTinyConfig;
  const std::string out = (dir.path / "busy").string();
  const OutputLock held(out);  // as a running command holds it
  const std::string message = "safedock: error: the output folder '" + out + "' is in use by process " +
                              std::to_string(::getpid()) + " (lock file '" + out +
                              ".lock'); wait for it to end or choose another folder";
  const std::string config = " --config " + (dir.path / "tiny.yaml").string();
  for (const std::string& command :
       std::vector<std::string>{"simulate --episodes 1", "demo", "train" + config, "experiment" + config,
                                "validate pendulum --steps 4096"}) {
    const CliRun run = RunCli(command + " --out " + out);
    INFO(command << ": " << run.output);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.output, Catch::Contains(message));
    CHECK_THAT(run.output, !Catch::Contains("training") && !Catch::Contains("simulating"));
  }
  CHECK(Entries(dir.path) == std::vector<std::string>{"busy.lock", "tiny.yaml"});
}

TEST_CASE("train and experiment: a failure before the first checkpoint leaves no run folder") {
  TempFolder dir;
  std::ofstream(dir.path / "tiny.yaml") << kTinyConfig;
  const std::string out = (dir.path / "run").string();
  // config.yaml and scenario.yaml fit, psi1_before.csv (the first evaluation's trajectories) does not.
  const CliRun run = RunCliWith(kSmallFileLimit, "train --config " + (dir.path / "tiny.yaml").string() + " --out " + out);
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("safedock: error: cannot write '" + out + "/psi1_before.csv': " +
                                         std::strerror(EFBIG)));
  CHECK(Entries(dir.path) == std::vector<std::string>{"tiny.yaml"});
  // experiment: the same failure in its first run leaves neither that run's folder nor the experiment's.
  const std::string exp = (dir.path / "experiment").string();
  const CliRun experiment =
      RunCliWith(kSmallFileLimit, "experiment --config " + (dir.path / "tiny.yaml").string() + " --out " + exp);
  INFO(experiment.output);
  CHECK(experiment.exit_code == 1);
  CHECK_THAT(experiment.output, Catch::Contains("cannot write '" + exp + "/funnel_on/psi1_before.csv': " +
                                                std::strerror(EFBIG)));
  CHECK(Entries(dir.path) == std::vector<std::string>{"tiny.yaml"});
}

}  // namespace
}  // namespace safedock
