// SimulateOpenLoop, ReadInputSchedule and OpenLoopCsv (diagrams/open_loop.h) on an
// integrator x' = u, whose piecewise-constant input integrates exactly by hand.
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "safedock/common/csv.h"
#include "safedock/diagrams/open_loop.h"
#include "safedock/systems/primitives/integrator.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

TEST_CASE("SimulateOpenLoop: an integrator under a piecewise-constant input, row per switching time") {
  const Integrator integrator(2);
  InputSchedule schedule;
  schedule.t = {1.0, 2.0, 4.0};
  schedule.u = {Eigen::Vector2d(1.0, -2.0), Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(-1.0, 3.0)};
  SimulatorConfig config;
  config.integrator = IntegratorScheme::kRk4;  // exact for a constant derivative
  const auto rows = SimulateOpenLoop(integrator, schedule, Eigen::Vector2d(10.0, 0.0), 5.0, config);
  REQUIRE(rows.size() == 4);
  // x(2) = x(1) + 1 u0, x(4) = x(2) + 2 u1, x(5) = x(4) + 1 u2.
  const Eigen::Vector2d expected[] = {{10.0, 0.0}, {11.0, -2.0}, {12.0, -2.0}, {11.0, 1.0}};
  const double times[] = {1.0, 2.0, 4.0, 5.0};
  for (int k = 0; k < 4; ++k) {
    INFO("row " << k);
    CHECK(rows[k].t == times[k]);
    CHECK(rows[k].state[0] == Approx(expected[k][0]).margin(1e-9));
    CHECK(rows[k].state[1] == Approx(expected[k][1]).margin(1e-9));
  }
  CHECK(rows[3].u == schedule.u[2]);  // the last row holds the last input
  CHECK_THROWS_AS(SimulateOpenLoop(integrator, schedule, Eigen::Vector2d::Zero(), 4.0, config), std::invalid_argument);
  CHECK_THROWS_AS(SimulateOpenLoop(integrator, InputSchedule{}, Eigen::Vector2d::Zero(), 1.0, config),
                  std::invalid_argument);
}

TEST_CASE("ReadInputSchedule and OpenLoopCsv: the named columns, times increasing, a row back as written") {
  testing::TempFolder dir("safedock_open_loop_test");
  const std::string path = (dir.path / "in.csv").string();
  std::ofstream(path) << "t,a,b\n0,1,2\n0.5,3,4\n";
  const InputSchedule schedule = ReadInputSchedule(path, {"a", "b"});
  REQUIRE(schedule.t == std::vector<double>{0.0, 0.5});
  CHECK(schedule.u[1] == Eigen::Vector2d(3.0, 4.0));
  std::ofstream(path) << "t,a,b\n1,1,2\n1,3,4\n";
  CHECK_THROWS_WITH(ReadInputSchedule(path, {"a", "b"}), Catch::Contains(path + ":3: time 1 is not after"));
  std::ofstream(path) << "t,a\n0,1\n";
  CHECK_THROWS(ReadInputSchedule(path, {"a", "b"}));  // the header names the inputs

  std::vector<OpenLoopRow> rows{{0.25, Eigen::Vector2d(1.0, -0.5), Eigen::VectorXd::Constant(1, 7.0)}};
  const std::string csv = OpenLoopCsv(rows, {"x", "y"}, {"u"});
  CHECK(csv == "t,x,y,u\n0.25,1,-0.5,7\n");
}

}  // namespace
}  // namespace safedock
