// `safedock simulate open-loop` and `safedock check-high-gain`, run as processes.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"

#include "safedock/common/csv.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;

using Run = safedock::testing::CliRun;
using safedock::testing::RunCli;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("safedock_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void Write(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

const char* kHeader = "t,u1,u2,u3,u4,u5,u6,u7,u8,u9\n";

TEST_CASE("open-loop: a force through the system's centre of mass accelerates it as a point mass") {
  const SatelliteDynamics dynamics;
  const Vector9d q0 = Vector9d::Zero();
  // The offset from the body's centre of mass to the system's, in B (q = 0: B = N).
  const Eigen::Vector3d c = dynamics.CenterOfMass(q0);
  const Eigen::Vector3d force = 50.0 * c.normalized();  // N, along the offset: no torque about the CoM
  const fs::path input = Scratch("force.csv"), out = Scratch("force_traj.csv");
  std::ostringstream csv;
  csv << kHeader;
  for (double t : {0.0, 1.0, 2.5}) {
    csv << t << "," << FormatDouble(force[0]) << "," << FormatDouble(force[1]) << "," << FormatDouble(force[2])
        << ",0,0,0,0,0,0\n";
  }
  Write(input, csv.str());
  const Run run = RunCli("simulate open-loop --input " + input.string() + " --t-final 4 --out " + out.string() +
                         " --rtol 1e-11 --atol 1e-12");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const NumericCsv traj = ReadNumericCsv(out.string());
  const std::string expected_header =
      "t,x,y,z,phi,theta,psi,theta1,psi1,theta2,x_dot,y_dot,z_dot,phi_dot,theta_dot,psi_dot,theta1_dot,psi1_dot,"
      "theta2_dot,u1,u2,u3,u4,u5,u6,u7,u8,u9";
  std::string header;
  for (const auto& h : traj.header) header += (header.empty() ? "" : ",") + h;
  CHECK(header == expected_header);
  REQUIRE(traj.rows.size() == 4);  // three input rows plus the final time
  const double times[] = {0.0, 1.0, 2.5, 4.0};
  for (int k = 0; k < 4; ++k) {
    const auto& row = traj.rows[k];
    CHECK(row[0] == times[k]);
    CHECK(row[19] == Approx(force[0]).epsilon(1e-15));  // the input applied from this row on
    Vector9d q;
    for (int i = 0; i < 9; ++i) q[i] = row[1 + i];
    const Eigen::Vector3d expected = c + force / dynamics.TotalMass() * (0.5 * times[k] * times[k]);
    CHECK((dynamics.CenterOfMass(q) - expected).norm() < 1e-8);
    CHECK(std::abs(q[3]) + std::abs(q[4]) + std::abs(q[5]) < 1e-9);  // no rotation
  }
}

TEST_CASE("open-loop: every bad input is refused with its file, line and reason, and nothing is written") {
  struct Case {
    std::string name, contents, extra, expected;
  };
  const std::string row = "0,0,0,0,0,0,0,0,0,0\n";
  const Case cases[] = {
      {"missing_column", "t,u1,u2,u3,u4,u5,u6,u7,u8\n0,0,0,0,0,0,0,0,0\n", "", ":1: header is 't,u1,u2,u3,u4,u5,u6,u7,u8'"},
      {"extra_column", std::string(kHeader) + "0,0,0,0,0,0,0,0,0,0,7\n", "", ":2: has 11 columns, expected 10"},
      {"not_increasing", std::string(kHeader) + row + "1,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0\n", "",
       ":4: time 1 is not after the previous row's time 1"},
      {"not_a_number", std::string(kHeader) + "0,0,0,abc,0,0,0,0,0,0\n", "", ":2: column 'u3' is 'abc', expected a number"},
      {"nan", std::string(kHeader) + "0,0,0,0,0,nan,0,0,0,0\n", "", ":2: column 'u5' is 'nan', expected a finite number"},
      {"short_state", std::string(kHeader) + row, "--initial-state 1,2,3", "--initial-state: got 3 values, expected 18"},
      {"bad_state", std::string(kHeader) + row, "--initial-state 0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,x",
       "value 18 is 'x', expected a finite number"},
      {"late_final", std::string(kHeader) + row + "5,0,0,0,0,0,0,0,0,0\n", "", "--t-final 4 must be after the last input time 5"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path input = Scratch(c.name + ".csv"), out = Scratch(c.name + "_out.csv");
    Write(input, c.contents);
    const Run run = RunCli("simulate open-loop --input " + input.string() + " --t-final 4 --out " + out.string() + " " + c.extra);
    INFO(run.output);
    CHECK(run.exit_code != 0);
    CHECK_THAT(run.output, Catch::Contains(c.expected));
    CHECK_FALSE(fs::exists(out));
  }
  const Run missing = RunCli("simulate open-loop --input /nonexistent/in.csv --t-final 4 --out " + Scratch("x.csv").string());
  CHECK(missing.exit_code != 0);
  CHECK_THAT(missing.output, Catch::Contains("/nonexistent/in.csv: cannot open the file"));
}

TEST_CASE("CLI numbers that would never end or overflow are refused with the limit") {
  const fs::path input = Scratch("numbers.csv"), out = Scratch("numbers_out.csv");
  Write(input, std::string(kHeader) + "0,0,0,0,0,0,0,0,0,0\n");
  const std::string open_loop = "simulate open-loop --input " + input.string() + " --out " + out.string();
  const std::pair<std::string, std::string> cases[] = {
      {open_loop + " --t-final inf", "--t-final inf is out of range, expected at most 1e+06 s"},
      {open_loop + " --t-final 1e12", "--t-final 1e+12 is out of range"},
      {"check-high-gain --points 100000", "--points 100000 is out of range, expected 2 <= --points <= 100"},
      {"check-high-gain --points 1", "--points 1 is out of range"},
      {"validate pendulum --steps 1000000000000000 --out " + Scratch("pendulum").string(),
       "--steps 1000000000000000 is out of range, expected 4096 (one iteration) <= --steps <= 4096000000"},
  };
  for (const auto& [args, expected] : cases) {
    const Run run = RunCli(args);
    INFO(args << ": " << run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains("safedock: error: " + expected));
  }
  CHECK_FALSE(fs::exists(out));
  const Run episodes = RunCli("simulate --episodes 2000000 --out " + Scratch("episodes").string());
  CHECK(episodes.exit_code == 2);
  CHECK_THAT(episodes.output, Catch::Contains("--episodes must be <= 1000000, got 2000000"));
  for (const char* command : {"simulate", "train", "experiment", "evaluate --policy x.ckpt", "validate pendulum"}) {
    const Run run = RunCli(std::string(command) + " --seed -3 --out " + Scratch("seed").string());
    INFO(command << ": " << run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains("--seed") && Catch::Contains("without a sign, got '-3'"));
  }
}

TEST_CASE("CLI paths: an empty --out and an input that is a directory are refused") {
  const fs::path input = Scratch("paths.csv");
  Write(input, std::string(kHeader) + "0,0,0,0,0,0,0,0,0,0\n");
  const std::vector<std::string> commands = {"demo", "simulate", "simulate open-loop --t-final 4 --input " + input.string(),
                                             "train", "experiment", "evaluate --policy x.ckpt", "validate pendulum"};
  for (const std::string& command : commands) {
    const Run run = RunCli(command + " --out ''");
    INFO(command << ": " << run.output);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.output, Catch::Contains("--out") && Catch::Contains("an empty path is refused"));
  }
  const std::string dir = Scratch("a_folder").string();
  fs::create_directories(dir);
  const std::pair<std::string, std::string> cases[] = {
      {"simulate open-loop --t-final 4 --input " + dir + " --out " + Scratch("o.csv").string(), "CSV file '" + dir + "'"},
      {"simulate --config " + dir + " --out " + Scratch("o").string(), "scenario file '" + dir + "'"},
      {"train --config " + dir + " --out " + Scratch("o").string(), "training config '" + dir + "'"},
      {"train --resume " + dir + " --out " + Scratch("o").string(), "checkpoint '" + dir + "'"},
  };
  for (const auto& [args, expected] : cases) {
    const Run run = RunCli(args);
    INFO(args << ": " << run.output);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.output, Catch::Contains("safedock: error:") && Catch::Contains(expected) &&
                               Catch::Contains("is a directory"));
  }
}

TEST_CASE("open-loop: an initial state from a CSV file is used") {
  const fs::path input = Scratch("spin.csv"), out = Scratch("spin_out.csv"), state = Scratch("state.csv");
  Write(input, std::string(kHeader) + "0,0,0,0,0,0,0,0,0,0\n");
  Write(state,
        "x,y,z,phi,theta,psi,theta1,psi1,theta2,x_dot,y_dot,z_dot,phi_dot,theta_dot,psi_dot,theta1_dot,psi1_dot,"
        "theta2_dot\n1,2,3,0,0,0,0.5,0.2,-0.3,0.1,0,0,0,0,0,0,0,0\n");
  const Run run = RunCli("simulate open-loop --input " + input.string() + " --t-final 2 --out " + out.string() +
                         " --initial-state " + state.string() + " --integrator rk4");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const NumericCsv traj = ReadNumericCsv(out.string());
  REQUIRE(traj.rows.size() == 2);
  CHECK(traj.rows[0][1] == 1.0);
  CHECK(traj.rows[1][1] == Approx(1.0 + 0.1 * 2.0).epsilon(1e-12));  // free drift at 0.1 m/s
  CHECK(traj.rows[1][7] == Approx(0.5).epsilon(1e-12));               // arm locked
}

TEST_CASE("check-high-gain prints the three minima and succeeds on a coarse grid") {
  const Run run = RunCli("check-high-gain --points 3");
  INFO(run.output);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("sym(g^T M11)") && Catch::Contains("sym(B(q))") &&
                             Catch::Contains("positive definite everywhere on the grid"));
  const Run bad = RunCli("check-high-gain --points 1");
  CHECK(bad.exit_code != 0);
}

}  // namespace
}  // namespace safedock
