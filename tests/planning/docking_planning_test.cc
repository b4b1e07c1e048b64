// planning/docking/docking_planning.h: ScenarioClearance against the scene a reference
// file holds, measured directly by SceneClearance.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "safedock/common/trajectories/quintic_spline.h"
#include "safedock/common/trajectories/reference_file.h"
#include "safedock/planning/docking/docking_planning.h"
#include "safedock/planning/scene.h"
#include "safedock/planning/scene_clearance.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

TEST_CASE("ScenarioClearance: none for the paper's reference or a file without a scene, the file's scene otherwise") {
  CHECK(ScenarioClearance(DockingScenario()) == nullptr);
  testing::TempFolder dir("safedock_docking_planning_test");
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, 9);
  const std::string reference = ReferenceFileYaml(QuinticSpline({0.0, 30.0}, zero, zero, zero));
  DockingScenario bare;
  bare.reference = (dir.path / "bare.yaml").string();
  std::ofstream(bare.reference) << reference;
  CHECK(ScenarioClearance(bare) == nullptr);
  DockingScenario planned;
  planned.reference = (dir.path / "planned.yaml").string();
  Scene scene = DefaultDockingScene();
  scene.target_pose[0] += 0.25;  // not the default: the clearance must come from the file
  {
    std::ofstream out(planned.reference);
    out << reference << (reference.back() == '\n' ? "" : "\n") << "scene:\n";
    std::istringstream lines(SceneToYaml(scene));
    for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  }
  const auto clearance = ScenarioClearance(planned);
  REQUIRE(clearance != nullptr);
  const SceneClearance direct(scene), default_scene(DefaultDockingScene());
  const Vector9d q = scene.Configuration(scene.start);
  CHECK(clearance->Measure(q).smallest == direct.Measure(q).smallest);
  CHECK(clearance->Measure(q).to_obstacles == direct.Measure(q).to_obstacles);
  CHECK(clearance->Measure(q).to_obstacles != default_scene.Measure(q).to_obstacles);
}

}  // namespace
}  // namespace safedock
