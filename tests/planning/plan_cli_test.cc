// `safedock plan`, run as a process: the files it writes, and its errors.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "safedock/common/csv.h"
#include "safedock/common/output_lock.h"
#include "safedock/common/trajectories/reference_file.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/planning/reference_planner.h"
#include "tests/planning/independent_geometry.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;

struct Run {
  int exit_code;
  std::string output;
};

Run RunCli(const std::string& args) {
  const std::string command = std::string(SAFEDOCK_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST_CASE("safedock plan: writes a reference the docking scenario reads, a CSV and two figures") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "ref.yaml").string();
  const Run r = RunCli("plan --seed 3 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("certified on [0, 30] s"));
  const auto spline = LoadReferenceFile(out);
  CHECK(spline->end_time() == Approx(30.0));
  const NumericCsv csv = ReadNumericCsv((dir / "ref.csv").string());
  CHECK(csv.header.size() == 15);
  CHECK(csv.rows.size() == 601);  // every 0.05 s on [0, 30]
  CHECK(fs::file_size(dir / "ref_joints.png") > 1000);
  CHECK(fs::file_size(dir / "ref_clearance.png") > 1000);
  CHECK(fs::file_size(dir / "ref_tube.png") > 1000);
  CHECK(fs::file_size(dir / "ref_workspace.png") > 1000);
  CHECK_FALSE(fs::exists(dir / "ref_workspace_path.dat"));  // the figure's data is removed
  CHECK(fs::exists(dir / "ref.scenario.yaml"));
  CHECK(fs::exists(dir / "ref.train.yaml"));
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("certified: true") && Catch::Contains("planner: rrtconnect"));
  fs::remove_all(dir);
}

// A number after `"key": ` in `json` (the first occurrence after `from`).
double JsonNumber(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\": ", from);
  REQUIRE(at != std::string::npos);
  return std::stod(json.substr(at + key.size() + 4));
}

TEST_CASE("safedock plan --shape-funnel writes REF.scenario.yaml, and simulate on it reports clearance and collisions") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_shaped_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "ref.yaml").string();
  const Run r = RunCli("plan --shape-funnel --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("shaped funnel: 31 knots") && Catch::Contains("ref.scenario.yaml"));
  const DockingScenario scenario = LoadDockingScenario((dir / "ref.scenario.yaml").string());
  CHECK(scenario.reference == out);
  CHECK(scenario.horizon == 30.0);
  REQUIRE(scenario.funnel.kind == FunnelSpec::Kind::kProfile);
  CHECK(scenario.funnel.profile->max_phi() > 2.0 * scenario.funnel.profile->min_phi());
  const std::optional<Scene> scene = LoadReferenceScene(out);
  REQUIRE(scene);
  CHECK(scene->obstacles.size() == DefaultDockingScene().obstacles.size());

  const Run sim = RunCli("simulate --config " + (dir / "ref.scenario.yaml").string() + " --policy random --episodes 2 " +
                         "--out " + (dir / "run").string());
  INFO(sim.output);
  REQUIRE(sim.exit_code == 0);
  CHECK_THAT(sim.output, Catch::Contains("planned scene: 0 collision(s) in 2 episode(s)"));
  std::ifstream in(dir / "run" / "summary.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(json, Catch::Contains("\"collided\": false") && Catch::Contains("\"collisions\": 0"));
  // Episode 0's smallest distance to the target, independently from its CSV: between
  // the sampled lower bound of every target pair and the sampled distance of the links.
  const double reported = JsonNumber(json, "min_target_distance");
  const NumericCsv csv = ReadNumericCsv((dir / "run" / "episode_000.csv").string());
  const SatelliteDynamics dyn(scene->chaser);
  double lower = 1e9, upper = 1e9;
  for (const auto& row : csv.rows) {
    Vector9d q;
    for (int j = 0; j < 9; ++j) q[j] = row[1 + j];  // columns t, x, ..., theta2
    const SatelliteKinematics k = dyn.ForwardKinematics(q);
    for (int i = 0; i < static_cast<int>(scene->obstacles.size()); ++i) {
      const auto f = [&](const Eigen::Vector3d& x) { return test::PointObstacleDistance(*scene, i, x); };
      for (const Capsule& c : {k.link1_capsule, k.link2_capsule}) {
        double up = 0.0;
        lower = std::min(lower, test::CapsuleDistanceLowerBound(c.a, c.b, scene->chaser.link_radius, f, 200, &up));
        upper = std::min(upper, up);
      }
      lower = std::min(lower, f(k.body_position) - 0.5 * Eigen::Vector3d(1.0, 0.5, 0.5).norm());
    }
  }
  // The report is the minimum over every integrator step, the log's samples among them
  // (<= upper); between two samples 0.1 s apart a part's point moves at most
  // 0.05 s x its speed, bounded by |v| + 5 m x the sum of the angular rates (5 m
  // exceeds the chaser's reach from its centre), doubled for the speed between samples.
  double speed = 0.0;
  for (const auto& row : csv.rows) {
    double rates = 0.0;
    for (int j = 13; j < 19; ++j) rates += std::abs(row[j]);  // columns phi_dot .. theta2_dot
    speed = std::max(speed, std::hypot(row[10], row[11], row[12]) + 5.0 * rates);
  }
  CHECK(reported >= lower - 2.0 * speed * 0.05 - 1e-6);
  CHECK(reported <= upper + 1e-6);
  CHECK(upper - lower < 0.01);

  // Training and the experiment on the planned scenario (from another working directory:
  // the scenario names its reference relative to itself), tiny settings.
  std::ofstream(dir / "tiny.yaml") << "iterations: 1\nnum_environments: 2\nsteps_per_environment: 30\n"
                                      "hidden: [8, 8]\nnum_epochs: 1\nminibatch_size: 60\nevaluate_every: 1\n"
                                      "evaluation_episodes: 3\ncheckpoint_every: 1\nseed: 4\n";
  const std::string tiny = "--config " + (dir / "tiny.yaml").string() + " --scenario " +
                           (dir / "ref.scenario.yaml").string();
  const Run train = RunCli("train " + tiny + " --out " + (dir / "train").string());
  INFO(train.output);
  REQUIRE(train.exit_code == 0);
  CHECK_THAT(train.output, Catch::Contains("0 collisions, closest to the target"));
  const NumericCsv evaluation = ReadNumericCsv((dir / "train" / "evaluation.csv").string(), {},
                                               {"unstopped_collisions", "unstopped_min_target_distance"});
  const auto column = [&](const std::string& name) {
    const auto it = std::find(evaluation.header.begin(), evaluation.header.end(), name);
    REQUIRE(it != evaluation.header.end());
    return evaluation.rows.back()[static_cast<std::size_t>(it - evaluation.header.begin())];
  };
  CHECK(column("collisions") == 0.0);
  CHECK(column("min_target_distance") > 0.0);
  CHECK(column("active_fraction") > 0.0);
  const Run experiment = RunCli("experiment " + tiny + " --out " + (dir / "exp").string());
  INFO(experiment.output);
  REQUIRE(experiment.exit_code == 0);
  std::ifstream report_in(dir / "exp" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(report_in)), std::istreambuf_iterator<char>());
  CHECK_THAT(report, Catch::Contains("## Safety around the planned scene") &&
                         Catch::Contains("| with the certified tube, no episode collides at any iteration |") &&
                         Catch::Contains("run on to the horizon past their exit") &&
                         Catch::Contains("## Time the funnel is active"));
  CHECK(fs::file_size(dir / "exp" / "target_distance.png") > 1000);
  CHECK(fs::file_size(dir / "exp" / "active_fraction.png") > 1000);
  fs::remove_all(dir);
}

TEST_CASE("safedock plan with a relative --out: its scenario runs from any other folder") {
  safedock::testing::TempFolder tmp("safedock_plan_relative");
  fs::create_directories(tmp.path / "work");
  fs::create_directories(tmp.path / "elsewhere");
  const auto plan = safedock::testing::RunCliWith("cd " + (tmp.path / "work").string() + " &&",
                                                  "plan --iterations 2000 --out plans/ref.yaml");
  INFO(plan.output);
  REQUIRE(plan.exit_code == 0);
  const DockingScenario scenario = LoadDockingScenario((tmp.path / "work" / "plans" / "ref.scenario.yaml").string());
  CHECK(scenario.reference == (fs::absolute(tmp.path) / "work" / "plans" / "ref.yaml").lexically_normal().string());
  const auto sim = safedock::testing::RunCliWith(
      "cd " + (tmp.path / "elsewhere").string() + " &&",
      "simulate --config ../work/plans/ref.scenario.yaml --policy zero --episodes 1 --out sim");
  INFO(sim.output);
  CHECK(sim.exit_code == 0);
  CHECK_THAT(sim.output, Catch::Contains("planned scene: 0 collision(s) in 1 episode(s)"));
}

TEST_CASE("safedock plan: bad shaping and bound options are refused before planning, naming the option") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_shaping_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string out = " --out " + (dir / "ref.yaml").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--shape-funnel --min-phi 0", "--min-phi 0 is out of range"},
      {"--shape-funnel --min-phi nan", "--min-phi nan is out of range"},
      {"--shape-funnel --max-log-rate -1", "--max-log-rate -1 is out of range"},
      {"--shape-funnel --knot-spacing inf", "--knot-spacing inf is out of range"},
      {"--shape-funnel --min-phi 40", "--min-phi 40 exceeds the funnel's largest phi 30"},
      {"--bound tight", "--bound is 'tight', expected local or global"},
      {"--phi inf", "--phi inf must be > 0 and finite"},
  };
  for (const auto& [args, message] : cases) {
    const Run r = RunCli("plan " + args + out);
    INFO(args << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains(message));
    CHECK_THAT(r.output, !Catch::Contains("planning:"));
  }
  CHECK_FALSE(fs::exists(dir / "ref.yaml"));
  fs::remove_all(dir);
}

TEST_CASE("safedock plan --iterations: the same seed writes the same RRT* spline") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_iterations_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string splines[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = (dir / ("ref" + std::to_string(k) + ".yaml")).string();
    const Run r = RunCli("plan --planner rrtstar --iterations 300 --time-limit 60 --seed 5 --out " + out);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, !Catch::Contains("warning"));
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Catch::Contains("max_iterations: 300") && Catch::Contains("iterations: 300\n"));
    splines[k] = text.substr(0, text.find("certificate:"));  // the spline block; times differ
  }
  CHECK(splines[0] == splines[1]);
  fs::remove_all(dir);
}

TEST_CASE("safedock plan: failures are clear errors and write no reference") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_errors_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "ref.yaml").string();
  {
    std::ofstream scene(dir / "far.yaml");
    scene << "target:\n  pose: [6, 0, 0, 0, 0, 0]\n";
  }
  Run r = RunCli("plan --scene " + (dir / "far.yaml").string() + " --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("the grasp is unreachable"));
  {
    std::ofstream scene(dir / "bad.yaml");
    scene << "grasp:\n  standoff: -1\n";
  }
  r = RunCli("plan --scene " + (dir / "bad.yaml").string() + " --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("bad.yaml:2: grasp.standoff = -1 must be > 0"));
  r = RunCli("plan --planner dijkstra --out " + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("planner 'dijkstra' is unknown"));
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST_CASE("safedock plan: --out naming a folder is refused before planning, and the files appear all or none") {
  testing::TempFolder dir("safedock_plan_cli_output");
  fs::create_directories(dir.path / "ref.yaml");
  Run r = RunCli("plan --out " + (dir.path / "ref.yaml").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("safedock: error: '" + (dir.path / "ref.yaml").string() +
                                       "' is a folder, expected the name of a file to write"));
  CHECK_THAT(r.output, !Catch::Contains("planning:"));
  fs::remove(dir.path / "ref.yaml");
  // The figures fail (no gnuplot) after REF.csv is written: neither it nor REF.yaml appears.
  const std::string out = (dir.path / "ref.yaml").string();
  const testing::CliRun failed = testing::RunCliWith("env PATH=/nonexistent", "plan --out " + out);
  INFO(failed.output);
  CHECK(failed.exit_code == 1);
  CHECK_THAT(failed.output, Catch::Contains("gnuplot was not found"));
  CHECK(fs::is_empty(dir.path));
  // A reference being planned into the same file: refused, naming the pid.
  const OutputLock held(out);
  r = RunCli("plan --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("the output folder '" + out + "' is in use by process " +
                                       std::to_string(::getpid())));
  CHECK_THAT(r.output, !Catch::Contains("planning:"));
}

TEST_CASE("safedock plan: a non-finite or out-of-range duration or time limit or iteration budget is refused") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_numbers_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string out = (dir / "ref.yaml").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--duration inf", "--duration inf is out of range, expected 0 < --duration <= 10000 s"},
      {"--duration nan", "--duration nan is out of range"},
      {"--duration -1", "--duration -1 is out of range"},
      {"--duration 1e12", "--duration 1e+12 is out of range"},
      {"--time-limit inf", "--time-limit inf is out of range, expected 0 < --time-limit <= 86400 s"},
      {"--time-limit 0", "--time-limit 0 is out of range"},
      {"--iterations -5", "--iterations -5 is out of range, expected >= 0"},
  };
  for (const auto& [args, expected] : cases) {
    const Run r = RunCli("plan " + args + " --out " + out);
    INFO(args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains("safedock: error: " + expected));
  }
  const Run seed = RunCli("plan --seed -1 --out " + out);
  INFO(seed.output);
  CHECK(seed.exit_code == 2);
  CHECK_THAT(seed.output, Catch::Contains("--seed") && Catch::Contains("without a sign, got '-1'"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("safedock plan: an empty --out or a scene that is a directory is refused") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_paths_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "scene.yaml");
  Run r = RunCli("plan --out ''");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("--out") && Catch::Contains("an empty path is refused"));
  r = RunCli("plan --scene " + (dir / "scene.yaml").string() + " --out " + (dir / "ref.yaml").string());
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("safedock: error: scene file '" + (dir / "scene.yaml").string() +
                                       "' is a directory, expected a file"));
  CHECK_FALSE(fs::exists(dir / "ref.yaml"));
  fs::remove_all(dir);
}

TEST_CASE("safedock simulate: a planned reference with the initial error outside the funnel is refused") {
  const fs::path dir = fs::temp_directory_path() / ("safedock_plan_cli_precondition_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string reference = (dir / "ref.yaml").string();
  {
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, 9);
    std::ofstream out(reference);
    out << ReferenceFileYaml(QuinticSpline({0.0, 30.0}, zero, zero, zero));
  }
  DockingScenario scenario;
  scenario.reference = reference;
  scenario.funnel.phi = 30.0;  // radius 1/30
  scenario.initial_state[6] += 0.1;  // |e(0)| = 0.1: |e1(0)| = 3
  {
    std::ofstream config(dir / "scenario.yaml");
    config << DockingScenarioToYaml(scenario);
  }
  const Run r = RunCli("simulate --config " + (dir / "scenario.yaml").string() + " --out " + (dir / "run").string());
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("safedock: error:") && Catch::Contains("reference file '" + reference + "'") &&
                           Catch::Contains("|e1(0)| = 3 (needs < 1)"));
  CHECK_FALSE(fs::exists(dir / "run" / "summary.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace safedock
