// Planned reference files: round trip, the docking scenario's `reference` key, and
// errors that name the line and key.
#include "safedock/common/trajectories/reference_file.h"

#include <unistd.h>

#include <string>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"

namespace safedock {
namespace {

QuinticSpline Example() {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(3, 9), d = Eigen::MatrixXd::Zero(3, 9), dd = Eigen::MatrixXd::Zero(3, 9);
  v(1, 6) = 0.3;
  v(2, 6) = 1.0 / 3.0;
  v(1, 7) = -0.25;
  v(2, 8) = 1e-17;
  d(1, 6) = 0.01;
  dd(1, 7) = -0.001234567890123;
  return QuinticSpline({0.0, 10.0, 20.0}, v, d, dd);
}

TEST_CASE("Reference file: written and read back bit for bit") {
  const QuinticSpline s = Example();
  const auto back = ParseReferenceFile(ReferenceFileYaml(s) + "certificate:\n  certified: true\nplan: {x: 1}\n");
  CHECK(back->knots() == s.knots());
  CHECK(back->values() == s.values());
  CHECK(back->first_derivatives() == s.first_derivatives());
  CHECK(back->second_derivatives() == s.second_derivatives());
}

TEST_CASE("Reference file: a docking scenario naming the file drives TrajectorySource with the spline") {
  const std::string path = 
      (std::filesystem::temp_directory_path() / ("safedock_reference_file_test_" + std::to_string(::getpid()) + ".yaml")).string();
  {
    std::ofstream out(path);
    out << ReferenceFileYaml(Example());
  }
  DockingScenario scenario;
  scenario.reference = path;
  const auto reference = MakeScenarioReference(scenario);
  REQUIRE(reference->size() == 9);
  Eigen::VectorXd y(9), yd(9), ydd(9), ys(9), yds(9), ydds(9);
  const QuinticSpline s = Example();
  for (double t : {0.0, 3.3, 10.0, 17.1, 20.0, 25.0}) {
    reference->Evaluate(t, y, yd, ydd);
    s.Evaluate(t, ys, yds, ydds);
    CHECK(y == ys);
    CHECK(yd == yds);
    CHECK(ydd == ydds);
  }
  std::remove(path.c_str());
  scenario.reference = path + ".missing";
  CHECK_THROWS_WITH(MakeScenarioReference(scenario), Catch::Contains("cannot be read"));
  const std::string folder = path + ".d";
  std::filesystem::create_directories(folder);
  scenario.reference = folder;
  CHECK_THROWS_WITH(MakeScenarioReference(scenario),
                    Catch::Contains("reference file '" + folder + "' is a directory, expected a file"));
  std::filesystem::remove(folder);
}

TEST_CASE("Reference file: an initial error outside the funnel is refused before anything runs") {
  const std::string path = 
      (std::filesystem::temp_directory_path() / ("safedock_reference_precondition_" + std::to_string(::getpid()) + ".yaml")).string();
  {
    std::ofstream out(path);
    out << ReferenceFileYaml(Example());
  }
  DockingScenario scenario;
  scenario.reference = path;
  scenario.funnel.phi = 30.0;        // funnel radius 1/30
  scenario.initial_state[6] = 0.1;   // |e(0)| = 0.1: |e1(0)| = 3
  ValidateDockingScenario(scenario);  // the file is not read here
  const std::string where = "with the reference file '" + path + "'";
  CHECK_THROWS_WITH(MakeScenarioReference(scenario), Catch::Contains("|e1(0)| = 3 (needs < 1); phi(0) = 30") &&
                                                         Catch::Contains(where));
  CHECK_THROWS_WITH(MakeLearningDockingDiagram(scenario, DockingObservation::kFull),
                    Catch::Contains("|e1(0)| = 3 (needs < 1)") && Catch::Contains(where));
  scenario.initial_state[6] = 0.01;  // |e1(0)| = 0.3: inside
  CHECK_NOTHROW(MakeScenarioReference(scenario));
  std::remove(path.c_str());
}

TEST_CASE("Reference file: malformed files are refused with the line and key") {
  const std::string good = ReferenceFileYaml(Example());
  CHECK_THROWS_WITH(ParseReferenceFile("format: [unclosed\n", "ref.yaml"), Catch::Contains("ref.yaml:") &&
                                                                              Catch::Contains("YAML syntax error"));
  CHECK_THROWS_WITH(ParseReferenceFile(good + "extra: 1\n", "ref.yaml"),
                    Catch::Contains("unknown key 'extra'") && Catch::Contains("ref.yaml:"));
  std::string wrong_format = good;
  wrong_format.replace(wrong_format.find("safedock-reference-1"), 20, "other-format-9999999");
  CHECK_THROWS_WITH(ParseReferenceFile(wrong_format, "ref.yaml"), Catch::Contains("ref.yaml:1: format = 'other"));
  std::string bad_knots = good;
  bad_knots.replace(bad_knots.find("knots: [0, 10, 20]"), 18, "knots: [0, 30, 20]");
  CHECK_THROWS_WITH(ParseReferenceFile(bad_knots, "ref.yaml"),
                    Catch::Contains("spline.knots[2] = 20 does not exceed the previous knot"));
  std::string bad_number = good;
  bad_number.replace(bad_number.find("0.3,"), 4, "abc,");
  CHECK_THROWS_WITH(ParseReferenceFile(bad_number, "ref.yaml"),
                    Catch::Contains("spline.values[1][6] = 'abc' is not a number"));
  std::string short_row = good;
  short_row.replace(short_row.find("0.3, "), 5, "");
  CHECK_THROWS_WITH(ParseReferenceFile(short_row, "ref.yaml"), Catch::Contains("spline.values[1] has 8 entries, expected 9"));
  CHECK_THROWS_WITH(ParseReferenceFile("format: safedock-reference-1\n", "ref.yaml"),
                    Catch::Contains("spline is missing"));
}

TEST_CASE("Reference file: a key given twice is refused, at the top and inside the spline") {
  const std::string good = ReferenceFileYaml(Example());
  CHECK_THROWS_WITH(ParseReferenceFile(good + "format: safedock-reference-1\n", "ref.yaml"),
                    Catch::StartsWith("ref.yaml:") && Catch::Contains("duplicate key 'format' (first given at line 1)"));
  std::string twice = good;
  const auto knots = twice.find("  knots:");
  twice.insert(knots, "  knots: [0, 1, 2]\n");
  CHECK_THROWS_WITH(ParseReferenceFile(twice, "ref.yaml"), Catch::Contains("duplicate key 'spline.knots'"));
  // Informational blocks too: nothing in the file is read twice or half.
  CHECK_THROWS_WITH(ParseReferenceFile(good + "plan: {x: 1}\nplan: {x: 2}\n", "ref.yaml"),
                    Catch::Contains("duplicate key 'plan'"));
  CHECK_THROWS_WITH(ParseReferenceFile(good + "certificate:\n  lipschitz: {body: 1, body: 2}\n", "ref.yaml"),
                    Catch::Contains("duplicate key 'certificate.lipschitz.body'"));
}

}  // namespace
}  // namespace safedock
