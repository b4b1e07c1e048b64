// `mpirun -np N safedock verify|experiment` against one process: the same results,
// whatever the number of ranks; a failing rank ends the job. Registered only when the
// command is built with MPI; SAFEDOCK_MPIRUN is the launcher up to its rank count
// ("mpiexec [flags] -n").
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/learning/rl/checkpoint.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_folder.h"

namespace {

namespace fs = std::filesystem;
using safedock::testing::CliRun;
using safedock::testing::ReadAll;
using safedock::testing::RunCli;
using safedock::testing::RunCliWith;
using safedock::testing::TempFolder;

// Runs `env mpirun -np <ranks> safedock <args>` under a generous timeout, so that a job
// that hangs in a collective fails the test (exit code 124) instead of stalling the suite.
CliRun RunOnRanks(int ranks, const std::string& args, const std::string& env = "") {
  return RunCliWith(env + " timeout 300 " + SAFEDOCK_MPIRUN + " " + std::to_string(ranks), args);
}

// `text` without the lines that contain `word` (the timing fields).
std::string WithoutLines(const std::string& text, const std::string& word) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.find(word) == std::string::npos) out += line + "\n";
  }
  return out;
}

// A CSV without its columns named in `drop` (header-named: the timing columns).
std::string WithoutColumns(const std::string& csv, const std::vector<std::string>& drop) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cut(line);
    for (std::string cell; std::getline(cut, cell, ',');) cells.push_back(cell);
    if (keep.empty()) {
      for (const auto& name : cells) keep.push_back(std::find(drop.begin(), drop.end(), name) == drop.end());
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c >= keep.size() || keep[c]) out += cells[c] + ",";
    }
    out += "\n";
  }
  return out;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_CASE("mpirun -np 2 and -np 3 safedock verify give one process's results") {
  TempFolder tmp("mpi_verify");
  // 20 episodes and the search's generations of 50: 3 ranks get unequal shares.
  const std::string args = "verify --episodes 20 --classes random,greedy,search,noise --threads 1 --out ";
  const CliRun one = RunCli(args + (tmp.path / "one").string());
  INFO(one.output);
  REQUIRE(one.exit_code == 0);
  const std::string summary = ReadAll(tmp.path / "one" / "summary.json");
  REQUIRE(summary.find("wall_time_s") != std::string::npos);
  for (const int ranks : {2, 3}) {
    const fs::path out = tmp.path / ("ranks_" + std::to_string(ranks));
    const CliRun run = RunOnRanks(ranks, args + out.string());
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    CHECK(run.output.find("on each of " + std::to_string(ranks) + " MPI ranks") != std::string::npos);
    CHECK(Count(run.output, "results in ") == 1);  // rank 0 alone prints and writes
    CHECK(Count(run.output, "verify: random 20/20 episodes") == 1);
    CHECK(WithoutLines(ReadAll(out / "summary.json"), "wall_time_s") == WithoutLines(summary, "wall_time_s"));
    CHECK(ReadAll(out / "episodes.csv") == ReadAll(tmp.path / "one" / "episodes.csv"));
    for (const char* worst : {"random_1", "greedy_1", "search_1", "noise_1"}) {
      for (const char* file : {"episode.yaml", "scenario.yaml"}) {
        CHECK(ReadAll(out / "worst" / worst / file) == ReadAll(tmp.path / "one" / "worst" / worst / file));
      }
    }
    CHECK(ReadAll(out / "worst" / "search_1" / "actions.csv") ==
          ReadAll(tmp.path / "one" / "worst" / "search_1" / "actions.csv"));
  }
}

// As tests/apps/learning_cli_test.cc: two environments x 60 steps, seconds per run.
const char* kTinyConfig =
    "iterations: 2\nnum_environments: 2\nsteps_per_environment: 60\nhidden: [8, 8]\nnum_epochs: 2\n"
    "minibatch_size: 60\nevaluate_every: 1\nevaluation_episodes: 3\ncheckpoint_every: 1\nseed: 7\n";

TEST_CASE("mpirun -np 2 and -np 5 safedock experiment --seeds 2 give one process's runs and report") {
  TempFolder tmp("mpi_experiment");
  std::ofstream(tmp.path / "tiny.yaml") << kTinyConfig;
  const std::string args = "experiment --seeds 2 --threads 1 --config " + (tmp.path / "tiny.yaml").string() + " --out ";
  const CliRun one = RunCli(args + (tmp.path / "one").string());
  INFO(one.output);
  REQUIRE(one.exit_code == 0);
  const std::vector<std::string> timing = {"collect_s", "update_s"};  // progress.csv's timing columns
  for (const int ranks : {2, 5}) {
    const fs::path out = tmp.path / ("ranks_" + std::to_string(ranks));
    const CliRun run = RunOnRanks(ranks, args + out.string());
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    // Runs: seed 7 on, seed 8 on, seed 7 off, seed 8 off. On 2 ranks they are dealt
    // round robin; 5 ranks for 4 runs: run j on the ranks r = j mod 4, so the first
    // run trains data-parallel on ranks 0 and 4 (rank 0 prints for both).
    CHECK(run.output.find("rank 1 [funnel on seed 8]") != std::string::npos);
    CHECK(run.output.find(ranks == 2 ? "rank 1 [funnel off seed 8]" : "rank 3 [funnel off seed 8]") !=
          std::string::npos);
    if (ranks == 5) CHECK(run.output.find("ranks 0,4 [funnel on seed 7]") != std::string::npos);
    CHECK(run.output.find("rank 4 [") == std::string::npos);
    CHECK(Count(run.output, "report: ") == 1);
    for (const char* seed : {"seed_7", "seed_8"}) {
      for (const char* arm : {"funnel_on", "funnel_off"}) {
        for (const char* file : {"progress.csv", "evaluation.csv", "evaluation_episodes.csv", "psi1_after.csv"}) {
          const fs::path a = tmp.path / "one" / seed / arm / file, b = out / seed / arm / file;
          INFO(b.string());
          REQUIRE(fs::exists(b));
          CHECK(WithoutColumns(ReadAll(b), timing) == WithoutColumns(ReadAll(a), timing));
        }
      }
    }
    for (const char* file : {"series_return.csv", "series_evaluation.csv", "funnel_off_exit_times.csv"}) {
      CHECK(ReadAll(out / file) == ReadAll(tmp.path / "one" / file));
    }
    CHECK(WithoutLines(ReadAll(out / "report.md"), "Wall time") ==
          WithoutLines(ReadAll(tmp.path / "one" / "report.md"), "Wall time"));
  }
}

// Three environments, so that two ranks take unequal shares (2 + 1), and five
// evaluation episodes (3 + 2).
const char* kTrainConfig =
    "iterations: 3\nnum_environments: 3\nsteps_per_environment: 60\nhidden: [16, 16]\nnum_epochs: 2\n"
    "minibatch_size: 60\nevaluate_every: 1\nevaluation_episodes: 5\ncheckpoint_every: 1\nseed: 11\n";

// Whether run folders `a` and `b` hold the same training: every result file (progress
// without its timing columns) and the learner's sections of the last checkpoint, byte
// for byte.
void RequireSameTraining(const fs::path& a, const fs::path& b) {
  const std::vector<std::string> timing = {"collect_s", "update_s"};
  for (const char* file : {"progress.csv", "evaluation.csv", "evaluation_episodes.csv", "psi1_before.csv",
                           "psi1_after.csv"}) {
    INFO(file);
    REQUIRE(fs::exists(b / file));
    CHECK(WithoutColumns(ReadAll(b / file), timing) == WithoutColumns(ReadAll(a / file), timing));
  }
  const auto ca = safedock::rl::Checkpoint::Load((a / "checkpoints" / "latest.ckpt").string());
  const auto cb = safedock::rl::Checkpoint::Load((b / "checkpoints" / "latest.ckpt").string());
  for (const char* section : {"learner", "model", "policy_adam", "value_adam", "config", "scenario"}) {
    INFO(section);
    CHECK(cb.Get(section) == ca.Get(section));
  }
}

TEST_CASE("mpirun -np 2 and -np 3 safedock train equal one process over the same environments, bit for bit") {
  TempFolder tmp("mpi_train");
  std::ofstream(tmp.path / "train.yaml") << kTrainConfig;
  const std::string args = "train --threads 1 --config " + (tmp.path / "train.yaml").string() + " --out ";
  const CliRun one = RunCli(args + (tmp.path / "one").string());
  INFO(one.output);
  REQUIRE(one.exit_code == 0);
  for (const int ranks : {2, 3}) {
    const fs::path out = tmp.path / ("ranks_" + std::to_string(ranks));
    const CliRun run = RunOnRanks(ranks, args + out.string());
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    CHECK(run.output.find(std::to_string(ranks) + " processes x 1 thread(s)") != std::string::npos);
    CHECK(Count(run.output, "iteration 3/3") == 1);  // rank 0 alone prints
    RequireSameTraining(tmp.path / "one", out);
  }
}

#ifdef SAFEDOCK_TEST_PLANNING
TEST_CASE("mpirun -np 2 safedock train on a planned scene equals one process, collisions and the run-on pass too") {
  TempFolder tmp("mpi_planned");
  const CliRun plan = RunCli("plan --shape-funnel --iterations 2000 --out " + (tmp.path / "ref.yaml").string());
  INFO(plan.output);
  REQUIRE(plan.exit_code == 0);
  std::ofstream(tmp.path / "train.yaml") << kTrainConfig;
  // Without the funnel: every evaluation also runs its episodes on past the exit (collective).
  const std::string args = "train --threads 1 --funnel off --config " + (tmp.path / "train.yaml").string() +
                           " --scenario " + (tmp.path / "ref.scenario.yaml").string() + " --out ";
  const CliRun one = RunCli(args + (tmp.path / "one").string());
  INFO(one.output);
  REQUIRE(one.exit_code == 0);
  CHECK(one.output.find("run on past the exit: ") != std::string::npos);
  const CliRun two = RunOnRanks(2, args + (tmp.path / "two").string());
  INFO(two.output);
  REQUIRE(two.exit_code == 0);
  RequireSameTraining(tmp.path / "one", tmp.path / "two");
}
#endif

TEST_CASE("a data-parallel run resumes on another number of ranks and continues as one process would") {
  TempFolder tmp("mpi_resume");
  std::ofstream(tmp.path / "train.yaml") << kTrainConfig;
  const std::string config = " --threads 1 --config " + (tmp.path / "train.yaml").string();
  REQUIRE(RunCli("train" + config + " --out " + (tmp.path / "straight").string()).exit_code == 0);
  // 2 ranks for one iteration, then one process to the end.
  const fs::path a = tmp.path / "two_then_one";
  REQUIRE(RunOnRanks(2, "train --iterations 1" + config + " --out " + a.string()).exit_code == 0);
  const CliRun a2 = RunCli("train" + config + " --out " + a.string() + " --resume " +
                           (a / "checkpoints" / "latest.ckpt").string());
  INFO(a2.output);
  REQUIRE(a2.exit_code == 0);
  RequireSameTraining(tmp.path / "straight", a);
  // One process for one iteration, then 3 ranks to the end.
  const fs::path b = tmp.path / "one_then_three";
  REQUIRE(RunCli("train --iterations 1" + config + " --out " + b.string()).exit_code == 0);
  const CliRun b2 = RunOnRanks(3, "train" + config + " --out " + b.string() + " --resume " +
                                      (b / "checkpoints" / "latest.ckpt").string());
  INFO(b2.output);
  REQUIRE(b2.exit_code == 0);
  CHECK(b2.output.find("resuming") != std::string::npos);
  RequireSameTraining(tmp.path / "straight", b);
}

TEST_CASE("data-parallel training refuses more ranks than environments, with the reason") {
  TempFolder tmp("mpi_too_many");
  std::ofstream(tmp.path / "train.yaml") << kTrainConfig;
  const CliRun run = RunOnRanks(4, "train --threads 1 --config " + (tmp.path / "train.yaml").string() + " --out " +
                                       (tmp.path / "out").string());
  INFO(run.output);
  CHECK(run.exit_code != 0);
  CHECK(run.exit_code != 124);
  CHECK(run.output.find("needs at least one environment each, but num_environments = 3") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp.path / "out"));
}

TEST_CASE("a rank failing in the middle of a data-parallel run ends the job, and its last checkpoint resumes") {
  TempFolder tmp("mpi_fail_midway");
  std::ofstream(tmp.path / "train.yaml") << kTrainConfig;
  const std::string config = " --threads 1 --config " + (tmp.path / "train.yaml").string();
  REQUIRE(RunCli("train" + config + " --out " + (tmp.path / "straight").string()).exit_code == 0);
  const fs::path out = tmp.path / "run";
  const fs::path latest = out / "checkpoints" / "latest.ckpt";
  // The exchanges: the first evaluation (1); per iteration the samples, the learners'
  // checksum and the evaluation (2-4 for iteration 1, 5-7 for iteration 2; rank 0
  // writes each iteration's checkpoint before the next). Rank 1 fails at the 8th,
  // iteration 3's samples, while rank 0 waits in it or still writes checkpoint 2.
  const CliRun run = RunOnRanks(2, "train" + config + " --out " + out.string(),
                                "SAFEDOCK_TEST_FAIL_RANK=1 SAFEDOCK_TEST_FAIL_EXCHANGE=8");
  INFO(run.output);
  CHECK(run.exit_code != 0);
  CHECK(run.exit_code != 124);  // timeout: the job hung
  CHECK(run.output.find("safedock: error (rank 1 of 2): injected failure on rank 1 at exchange 8") !=
        std::string::npos);
  REQUIRE(fs::exists(latest));
  // Whole (Load checks the checksum), at iteration 1 or 2: never a torn file.
  const std::string learner = safedock::rl::Checkpoint::Load(latest.string()).Get("learner");
  CHECK((learner.find("iteration 1\n") != std::string::npos || learner.find("iteration 2\n") != std::string::npos));
  CHECK(learner.find("iteration 3\n") == std::string::npos);
  // The last checkpoint is whole and continues the run as if nothing had happened.
  const CliRun resumed = RunOnRanks(2, "train" + config + " --out " + out.string() + " --resume " + latest.string());
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  RequireSameTraining(tmp.path / "straight", out);
}

TEST_CASE("a failing rank ends the whole job with its error, not a hang") {
  TempFolder tmp("mpi_fail");
  for (const char* command : {"verify --episodes 4 --classes random", "experiment --iterations 1",
                              "train --iterations 1"}) {
    const CliRun run = RunOnRanks(2, std::string(command) + " --out " + (tmp.path / "out").string(),
                                     "SAFEDOCK_TEST_FAIL_RANK=1");
    INFO(run.output);
    CHECK(run.exit_code != 0);
    CHECK(run.exit_code != 124);  // timeout: the job hung
    CHECK(run.output.find("safedock: error (rank 1 of 2): ") != std::string::npos);
    CHECK(run.output.find("injected failure on rank 1") != std::string::npos);
  }
}

TEST_CASE("commands that do not spread over ranks refuse to run on two") {
  const CliRun run = RunOnRanks(2, "config");
  INFO(run.output);
  CHECK(run.exit_code != 0);
  CHECK(run.output.find("runs as one process, not on 2 MPI ranks") != std::string::npos);
}

}  // namespace
