// `safedock train`, `evaluate` and `experiment`, run as processes on a tiny configuration.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"

#include "safedock/learning/rl/checkpoint.h"

namespace {

namespace fs = std::filesystem;

using Run = safedock::testing::CliRun;
using safedock::testing::RunCli;

fs::path Scratch() {
  const fs::path dir = fs::temp_directory_path() / ("safedock_learning_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Two environments x 60 steps, small networks, few epochs: seconds per iteration.
const char* kTinyConfig =
    "iterations: 2\nnum_environments: 2\nsteps_per_environment: 60\nhidden: [8, 8]\nnum_epochs: 2\n"
    "minibatch_size: 60\nevaluate_every: 1\nevaluation_episodes: 3\ncheckpoint_every: 1\nseed: 7\n";

TEST_CASE("train: a resumed run is identical to an uninterrupted one") {
  const fs::path dir = Scratch();
  Write(dir / "tiny.yaml", kTinyConfig);
  const std::string config = "--config " + (dir / "tiny.yaml").string();
  const Run straight = RunCli("train " + config + " --out " + (dir / "straight").string());
  REQUIRE(straight.exit_code == 0);
  CHECK(straight.output.find("iteration 2/2") != std::string::npos);
  CHECK(straight.output.find("ETA") != std::string::npos);
  const Run first = RunCli("train " + config + " --iterations 1 --out " + (dir / "resumed").string());
  REQUIRE(first.exit_code == 0);
  const Run second = RunCli("train " + config + " --out " + (dir / "resumed").string() + " --resume " +
                            (dir / "resumed/checkpoints/iteration_000001.ckpt").string());
  REQUIRE(second.exit_code == 0);
  CHECK(second.output.find("resuming") != std::string::npos);
  // Everything but the timing columns agrees bit for bit.
  auto strip_timing = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string line, out;
    while (std::getline(in, line)) {
      for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
      out += line + "\n";
    }
    return out;
  };
  CHECK(strip_timing(Read(dir / "resumed/progress.csv")) == strip_timing(Read(dir / "straight/progress.csv")));
  CHECK(Read(dir / "resumed/evaluation.csv") == Read(dir / "straight/evaluation.csv"));
  CHECK(Read(dir / "resumed/evaluation_episodes.csv") == Read(dir / "straight/evaluation_episodes.csv"));
  // One thread (collection and update) gives the same run as two, bit for bit.
  const Run one = RunCli("train " + config + " --threads 1 --out " + (dir / "one").string());
  REQUIRE(one.exit_code == 0);
  CHECK(strip_timing(Read(dir / "one/progress.csv")) == strip_timing(Read(dir / "straight/progress.csv")));
  CHECK(Read(dir / "one/evaluation_episodes.csv") == Read(dir / "straight/evaluation_episodes.csv"));
  CHECK(fs::exists(dir / "straight/psi1_before.csv"));
  CHECK(fs::exists(dir / "straight/checkpoints/latest.ckpt"));

  // A damaged checkpoint is refused with the reason, and nothing is trained.
  std::string bytes = Read(dir / "straight/checkpoints/iteration_000001.ckpt");
  bytes[bytes.size() / 2] ^= 0x10;
  Write(dir / "flipped.ckpt", bytes);
  const Run flipped = RunCli("train " + config + " --out " + (dir / "x").string() + " --resume " +
                             (dir / "flipped.ckpt").string());
  CHECK(flipped.exit_code == 1);
  CHECK(flipped.output.find("flipped.ckpt") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x/progress.csv"));
  Write(dir / "short.ckpt", bytes.substr(0, 100));
  const Run truncated = RunCli("train " + config + " --resume " + (dir / "short.ckpt").string() + " --out " +
                               (dir / "x").string());
  CHECK(truncated.exit_code == 1);
  CHECK(truncated.output.find("truncated") != std::string::npos);
  // Another configuration is refused, naming the difference.
  Write(dir / "other.yaml", std::string(kTinyConfig) + "learning_rate: 0.001\n");
  const Run other = RunCli("train --config " + (dir / "other.yaml").string() + " --out " + (dir / "x").string() +
                           " --resume " + (dir / "straight/checkpoints/latest.ckpt").string());
  CHECK(other.exit_code == 1);
  CHECK(other.output.find("learning_rate") != std::string::npos);
  // So is another funnel-exit test: its results are not comparable.
  Write(dir / "continuous.yaml", std::string(kTinyConfig) + "violation_test: continuous\n");
  const Run exit_test = RunCli("train --config " + (dir / "continuous.yaml").string() + " --out " +
                               (dir / "x").string() + " --resume " +
                               (dir / "straight/checkpoints/latest.ckpt").string());
  CHECK(exit_test.exit_code == 1);
  CHECK(exit_test.output.find("'violation_test: sampled") != std::string::npos);

  // evaluate: the checkpoint's policy, trajectories and a summary.
  const Run eval = RunCli("evaluate --policy " + (dir / "straight/checkpoints/latest.ckpt").string() +
                          " --episodes 3 --out " + (dir / "eval").string());
  REQUIRE(eval.exit_code == 0);
  CHECK(fs::exists(dir / "eval/episode_002.csv"));
  const std::string summary = Read(dir / "eval/summary.json");
  CHECK(summary.find("\"violations\": 0") != std::string::npos);
  // It runs the policy in the docking diagram, drawing the actions the training's own
  // evaluation drew (through the environment) for this checkpoint: the same return.
  {
    std::istringstream rows(Read(dir / "straight/evaluation.csv"));
    std::string line, last;
    while (std::getline(rows, line)) last = line;
    std::vector<std::string> fields;
    std::istringstream cells(last);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    REQUIRE(fields.size() > 2);
    const double trained_eval = std::stod(fields[2]);  // mean_return
    const auto at = summary.find("\"mean_return\": ");
    REQUIRE(at != std::string::npos);
    CHECK(std::stod(summary.substr(at + 15)) == Approx(trained_eval).epsilon(1e-12));
  }
  // `simulate --policy CKPT` is the same run, plus figures.
  const Run sim = RunCli("simulate --policy " + (dir / "straight/checkpoints/latest.ckpt").string() +
                         " --episodes 1 --out " + (dir / "sim").string());
  REQUIRE(sim.exit_code == 0);
  CHECK(Read(dir / "sim/episode_000.csv") == Read(dir / "eval/episode_000.csv"));
  // Other safety filters, chosen on the command line; bad choices are refused.
  const Run cbf = RunCli("evaluate --policy " + (dir / "straight/checkpoints/latest.ckpt").string() +
                         " --filter cbf --episodes 1 --out " + (dir / "cbf").string());
  REQUIRE(cbf.exit_code == 0);
  CHECK(Read(dir / "cbf/summary.json").find("\"filter\": \"cbf\"") != std::string::npos);
  const Run bad = RunCli("evaluate --policy " + (dir / "straight/checkpoints/latest.ckpt").string() +
                         " --filter shield --out " + (dir / "bad").string());
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("--filter is 'shield', expected dwell_time_funnel, funnel, cbf or none") != std::string::npos);
  const Run contradiction = RunCli("simulate --funnel off --filter cbf --out " + (dir / "bad").string());
  CHECK(contradiction.exit_code == 2);
  CHECK(contradiction.output.find("--funnel off contradicts --filter cbf") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("train: a bad config names the file, line and key") {
  const fs::path dir = Scratch();
  Write(dir / "bad.yaml", "iterations: 2\ngamma: 1.5\n");
  const Run r = RunCli("train --config " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("bad.yaml:2: gamma = 1.5 is out of range") != std::string::npos);
  Write(dir / "typo.yaml", "iterations: 2\nlearnin_rate: 0.1\n");
  const Run t = RunCli("train --config " + (dir / "typo.yaml").string() + " --out " + (dir / "out").string());
  CHECK(t.output.find("typo.yaml:2: unknown key 'learnin_rate'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST_CASE("train: a scenario given to --config, or a config to --scenario, is refused with the option that takes it") {
  const fs::path dir = Scratch();
  Write(dir / "scenario.yaml", "reference: paper\nactivation:\n  lambda: 0.7\n");
  Write(dir / "train.yaml", std::string(kTinyConfig) + "scenario: scenario.yaml\n");
  const std::string out = " --out " + (dir / "out").string();
  const Run as_config = RunCli("train --config " + (dir / "scenario.yaml").string() + out);
  CHECK(as_config.exit_code == 1);
  CHECK(as_config.output.find("scenario.yaml:2: activation is a map") != std::string::npos);
  CHECK(as_config.output.find("looks like a docking scenario: pass it with --scenario") != std::string::npos);
  const Run as_scenario = RunCli("train --scenario " + (dir / "train.yaml").string() + out);
  CHECK(as_scenario.exit_code == 1);
  CHECK(as_scenario.output.find("train.yaml:1: unknown key 'iterations'") != std::string::npos);
  CHECK(as_scenario.output.find("looks like a training config: pass it with --config") != std::string::npos);
  const Run missing = RunCli("experiment --scenario " + (dir / "none.yaml").string() + out);
  CHECK(missing.exit_code == 1);
  CHECK(missing.output.find("cannot open scenario file '" + (dir / "none.yaml").string() + "'") != std::string::npos);
  // A real scenario with a real config trains on it: its activation threshold is used.
  const Run both = RunCli("train --iterations 1 --config " + (dir / "train.yaml").string() + " --scenario " +
                          (dir / "scenario.yaml").string() + out);
  INFO(both.output);
  CHECK(both.exit_code == 0);
  CHECK(Read(dir / "out" / "scenario.yaml").find("lambda: 0.7") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("experiment: both runs and a report with the seed's figures") {
  const fs::path dir = Scratch();
  Write(dir / "tiny.yaml", kTinyConfig);
  const Run r = RunCli("experiment --config " + (dir / "tiny.yaml").string() + " --out " + (dir / "exp").string());
  REQUIRE(r.exit_code == 0);
  const std::string report = Read(dir / "exp/report.md");
  for (const char* figure : {"fig2b_return.png", "fig3a_violations.png", "fig3b_interventions.png",
                             "fig4a_psi1_before.png", "fig4b_psi1_after.png", "survival.png",
                             "funnel_off_exit_times.png"}) {
    CHECK(fs::file_size(dir / "exp" / figure) > 1000);
    CHECK(report.find(figure) != std::string::npos);
  }
  CHECK(report.find("with the funnel, no episode leaves it") != std::string::npos);
  CHECK(report.find("Funnel-exit test without the funnel: **sampled**") != std::string::npos);
  // Two iterations of the paper's ~500 decide nothing but a violation with the funnel.
  CHECK(report.find("**inconclusive**") != std::string::npos);
  CHECK(report.find("2 of the paper's ~500 iterations") != std::string::npos);
  CHECK(report.find("**holds**") == std::string::npos);
  CHECK(fs::exists(dir / "exp/funnel_off/progress.csv"));
  CHECK(fs::exists(dir / "exp/funnel_off/evaluation_episodes.csv"));
  CHECK(fs::exists(dir / "exp/series_evaluation.csv"));

  // The same folder with other settings is refused before anything runs.
  const Run other = RunCli("experiment --config " + (dir / "tiny.yaml").string() + " --seeds 2 --out " +
                           (dir / "exp").string());
  CHECK(other.exit_code != 0);
  CHECK(other.output.find("other settings") != std::string::npos);
  CHECK(!fs::exists(dir / "exp/seed_7"));
  // The same settings written by an earlier safedock (other comments, the scenario in
  // its old format) are the same experiment: it is resumed, not refused.
  std::string old = Read(dir / "exp/experiment.yaml");
  std::string stripped;
  std::istringstream lines(old);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t comment = line.find("  #");
    stripped += (comment == std::string::npos ? line : line.substr(0, comment)) + "\n";
  }
  REQUIRE(stripped != old);
  Write(dir / "exp/experiment.yaml", stripped);
  const Run again = RunCli("experiment --config " + (dir / "tiny.yaml").string() + " --out " + (dir / "exp").string());
  CHECK(again.exit_code == 0);
  CHECK(Read(dir / "exp/experiment.yaml") == old);  // rewritten in today's format
  // A folder that is not an experiment's is refused too.
  const Run not_ours = RunCli("experiment --config " + (dir / "tiny.yaml").string() + " --out " +
                              (dir / "exp/funnel_on").string());
  CHECK(not_ours.exit_code != 0);
  CHECK(not_ours.output.find("not an experiment folder") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("experiment --seeds 2: a folder per seed, figures with a band, a table per seed") {
  const fs::path dir = Scratch();
  Write(dir / "tiny.yaml", std::string(kTinyConfig) + "violation_test: continuous\n");
  const Run r = RunCli("experiment --config " + (dir / "tiny.yaml").string() + " --iterations 1 --seeds 2 --out " +
                       (dir / "exp").string());
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(dir / "exp/seed_7/funnel_on/progress.csv"));
  CHECK(fs::exists(dir / "exp/seed_8/funnel_off/progress.csv"));
  const std::string report = Read(dir / "exp/report.md");
  CHECK(report.find("2 training seed(s) per arm (7, 8)") != std::string::npos);
  CHECK(report.find("Funnel-exit test without the funnel: **continuous**") != std::string::npos);
  CHECK(report.find("| 8 | ") != std::string::npos);  // the per-seed table
  // The band CSV: mean, min and max over the seeds.
  const std::string series = Read(dir / "exp/series_return.csv");
  CHECK(series.rfind("iteration,on_return_mean,on_return_min,on_return_max,off_return_mean", 0) == 0);
  fs::remove_all(dir);
}

// `ckpt` with section `name` passed through `edit`, saved (with a valid checksum) as `out`.
template <typename Edit>
void RewriteSection(const fs::path& ckpt, const std::string& name, const fs::path& out, Edit edit) {
  const auto in = safedock::rl::Checkpoint::Load(ckpt.string());
  safedock::rl::Checkpoint copy(in.kind());
  for (const std::string& section : in.SectionNames()) {
    copy.Add(section, section == name ? edit(in.Get(section)) : in.Get(section));
  }
  copy.Save(out.string());
}

TEST_CASE("train --resume and evaluate: a checksummed checkpoint with bad values is refused with the section and value") {
  const fs::path dir = Scratch() / "semantic";
  fs::create_directories(dir);
  Write(dir / "tiny.yaml", kTinyConfig);
  const std::string config = "--config " + (dir / "tiny.yaml").string() + " --iterations 1";
  REQUIRE(RunCli("train " + config + " --out " + (dir / "run").string()).exit_code == 0);
  const fs::path latest = dir / "run/checkpoints/latest.ckpt";

  // Resuming a finished run says so and trains nothing.
  const Run done = RunCli("train " + config + " --out " + (dir / "again").string() + " --resume " + latest.string());
  INFO(done.output);
  CHECK(done.exit_code == 0);
  CHECK_THAT(done.output, Catch::Contains("the run is already complete (iteration 1 of 1)"));
  CHECK_FALSE(fs::exists(dir / "again/progress.csv"));

  // A run killed while writing checkpoints left temporaries: the next run on the folder removes them.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  REQUIRE(::waitpid(child, nullptr, 0) == child);  // `child` names no process now
  const fs::path stale = dir / "run/checkpoints" / ("latest.ckpt.tmp." + std::to_string(child) + ".Ab12Cd");
  const fs::path legacy = dir / "run/checkpoints/iteration_000001.ckpt.tmp.Xy34Zw";
  const fs::path in_flight = dir / "run/checkpoints" / ("latest.ckpt.tmp." + std::to_string(::getpid()) + ".Qw12Er");
  for (const fs::path& p : {stale, legacy, in_flight}) Write(p, std::string(100000, 'x'));
  const Run cleaned = RunCli("train " + config + " --out " + (dir / "run").string() + " --resume " + latest.string());
  INFO(cleaned.output);
  CHECK(cleaned.exit_code == 0);
  CHECK_THAT(cleaned.output, Catch::Contains("removed " + stale.string() + ", a temporary file left by a run that was killed"));
  CHECK_FALSE(fs::exists(stale));
  CHECK_FALSE(fs::exists(legacy));
  CHECK(fs::exists(in_flight));  // this process runs: its file may be in use
  fs::remove(in_flight);

  RewriteSection(latest, "model", dir / "nan.ckpt", [](std::string model) {
    const auto at = model.find("parameters ");
    const auto first = model.find_first_of(" \n", model.find_first_of(" \n", at) + 1) + 1;  // the first value
    return model.replace(first, model.find_first_of(" \n", first) - first, "nan");
  });
  RewriteSection(latest, "learner", dir / "negative.ckpt", [](std::string learner) {
    return learner.replace(learner.find("iteration 1"), 11, "iteration -4");
  });
  RewriteSection(latest, "progress", dir / "empty.ckpt", [](const std::string&) { return std::string(); });
  // The observation normaliser: its variance line is the fifth of its block.
  auto normaliser_line = [](std::string& model, int line) {
    std::size_t at = model.find("safedock-running-mean-std");
    for (int k = 0; k < line; ++k) at = model.find('\n', at) + 1;
    return at;
  };
  RewriteSection(latest, "model", dir / "nan_variance.ckpt", [&](std::string model) {
    const std::size_t at = normaliser_line(model, 4);
    return model.replace(at, model.find_first_of(" \n", at) - at, "nan");
  });
  RewriteSection(latest, "model", dir / "negative_count.ckpt", [&](std::string model) {
    const std::size_t at = model.find(' ', normaliser_line(model, 1)) + 1;
    return model.replace(at, model.find('\n', at) - at, "-5");
  });
  // Adam: a negative second moment (the first value after "v"), a moment vector of the wrong size.
  RewriteSection(latest, "policy_adam", dir / "negative_moment.ckpt", [](std::string adam) {
    const std::size_t at = adam.find("\nv\n") + 3;
    return adam.replace(at, adam.find('\n', at) - at, "-1");
  });
  std::string parameters;
  RewriteSection(latest, "value_adam", dir / "moment_size.ckpt", [&](std::string adam) {
    const std::size_t at = adam.find("\nparameters ") + 12, end = adam.find('\n', at);
    parameters = adam.substr(at, end - at);
    return adam.replace(at, end - at, std::to_string(std::stol(parameters) + 1));
  });
  RewriteSection(latest, "policy_adam", dir / "negative_step.ckpt", [](std::string adam) {
    const std::size_t at = adam.find("\nstep ") + 6;
    return adam.replace(at, adam.find('\n', at) - at, "-3");
  });
  struct Case {
    std::string command, file, expected;
  };
  const Case cases[] = {
      {"train " + config + " --resume", "nan.ckpt", "section 'model': Mlp::Read: parameter 0 of "},
      {"evaluate --episodes 1 --policy", "nan.ckpt", "section 'model': Mlp::Read: parameter 0 of "},
      {"train " + config + " --resume", "negative.ckpt", "section 'learner': iteration = -4 is negative, expected >= 0"},
      {"evaluate --episodes 1 --policy", "negative.ckpt", "section 'learner': iteration = -4 is negative"},
      {"train " + config + " --resume", "empty.ckpt", "section 'progress' is empty, expected its CSV header and rows"},
      {"train " + config + " --resume", "nan_variance.ckpt", "section 'model': RunningMeanStd::Read: variance 0 of "},
      {"evaluate --episodes 1 --policy", "nan_variance.ckpt", "section 'model': RunningMeanStd::Read: variance 0 of "},
      {"train " + config + " --resume", "negative_count.ckpt",
       "section 'model': RunningMeanStd::Read: count = -5 is negative, expected >= 0"},
      {"train " + config + " --resume", "negative_moment.ckpt",
       "section 'policy_adam': Adam::Read: second moment 0 of "},
      {"train " + config + " --resume", "moment_size.ckpt",
       "section 'value_adam': Adam::Read: the moments have " + std::to_string(std::stol(parameters) + 1) +
           " entries, expected " + parameters + " (the network's parameters)"},
      {"train " + config + " --resume", "negative_step.ckpt",
       "section 'policy_adam': Adam::Read: step = -3 is negative, expected >= 0"},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / c.file).string();
    const Run run = RunCli(c.command + " " + path + " --out " + (dir / "x").string());
    INFO(c.command << " " << c.file << ": " << run.output);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.output, Catch::Contains("safedock: error: checkpoint '" + path + "' " + c.expected));
  }
  for (const char* file : {"nan_variance.ckpt", "negative_moment.ckpt"}) {
    const Run run = RunCli("train " + config + " --resume " + (dir / file).string() + " --out " + (dir / "x").string());
    CHECK_THAT(run.output, Catch::Contains(std::string(file) == "nan_variance.ckpt"
                                               ? " is nan, expected a finite number >= 0"
                                               : " is -1, expected a finite number >= 0"));
  }
  // A refused checkpoint leaves no output folder, no temporary sibling and no lock file.
  CHECK_FALSE(fs::exists(dir / "x"));
  for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().filename().string().rfind("x.", 0) != 0);
  fs::remove_all(dir);
}

}  // namespace
