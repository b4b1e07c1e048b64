// The C++ truth for the Python environment tests (tests/python/test_environments.py):
// steps the library's VectorEnvironment of DockingEnvironments directly, with the
// actions the test wrote, and prints every reward and observation as C hex floats
// (bit-exact), so the test can compare DockingVectorEnv/DockingEnv with it bit for bit.
//
// Usage: docking_env_reference FUNNEL(on|off) OBSERVATION(full|seed) ENVS SEED THREADS ACTIONS_FILE
// ACTIONS_FILE: one line per step, ENVS x 9 numbers (environment 0's action first).
// Environment i resets with SEED + i and is stepped until its episode ends. Output,
// one line per step and environment that was stepped:
//   step env reward terminated truncated obs_0 ... obs_{d-1}
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/environments/vector_environment.h"

namespace {

using safedock::rl::DockingEnvironment;
using safedock::rl::DockingTask;
using safedock::rl::DockingTrainingConfig;
using safedock::rl::StepResult;
using safedock::rl::VectorEnvironment;

std::vector<Eigen::MatrixXd> ReadActions(const std::string& path, int envs) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Eigen::MatrixXd> steps;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream numbers(line);
    Eigen::MatrixXd actions(9, envs);
    for (int i = 0; i < envs; ++i) {
      for (int k = 0; k < 9; ++k) {
        std::string text;
        if (!(numbers >> text)) throw std::runtime_error(path + ": a line has fewer than " + std::to_string(9 * envs) + " numbers");
        actions(k, i) = std::stod(text);
      }
    }
    steps.push_back(actions);
  }
  return steps;
}

void PrintStep(int step, int env, const StepResult& r, const Eigen::MatrixXd& observations) {
  std::printf("%d %d %a %d %d", step, env, r.reward, r.terminated ? 1 : 0, r.truncated ? 1 : 0);
  for (Eigen::Index k = 0; k < observations.rows(); ++k) std::printf(" %a", observations(k, env));
  std::printf("\n");
}

int Run(int argc, char** argv) {
  if (argc != 7) {
    std::cerr << "usage: docking_env_reference on|off full|seed ENVS SEED THREADS ACTIONS_FILE\n";
    return 2;
  }
  DockingTrainingConfig config;  // the defaults safedock.DockingEnv starts from
  config.scenario.safety_filter = FunnelSwitched(config.scenario.safety_filter, std::string(argv[1]) == "on");
  config.observation = std::string(argv[2]) == "seed" ? safedock::DockingObservation::kSeed : safedock::DockingObservation::kFull;
  const int envs = std::stoi(argv[3]);
  const std::uint64_t seed = std::stoull(argv[4]);
  const auto task = DockingTask::Make(config.scenario, config.observation, config.exit_test);
  VectorEnvironment vector([&](int) { return std::make_unique<DockingEnvironment>(task); }, envs, std::stoi(argv[5]));
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < envs; ++i) seeds.push_back(seed + static_cast<std::uint64_t>(i));
  Eigen::MatrixXd observations;
  vector.ResetAll(seeds, &observations);
  std::vector<char> active(static_cast<std::size_t>(envs), 1);
  std::vector<StepResult> results;
  const std::vector<Eigen::MatrixXd> steps = ReadActions(argv[6], envs);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    vector.Step(steps[s], active, &observations, &results);
    for (int i = 0; i < envs; ++i) {
      if (!active[static_cast<std::size_t>(i)]) continue;
      PrintStep(static_cast<int>(s), i, results[static_cast<std::size_t>(i)], observations);
      if (results[static_cast<std::size_t>(i)].done()) active[static_cast<std::size_t>(i)] = 0;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "docking_env_reference: " << e.what() << "\n";
    return 1;
  }
}
