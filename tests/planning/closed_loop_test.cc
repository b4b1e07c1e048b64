// The docking loop driven by a planned reference: 50 seeds of the random policy stay
// inside the funnel the reference was certified for and never collide (dense,
// independent distance checks on the logged states).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "safedock/common/atomic_file.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/planning/scene_clearance.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "tests/planning/independent_geometry.h"

namespace safedock {
namespace {

TEST_CASE("Closed loop: the planned reference with the random policy stays in the funnel and never collides, 50 seeds") {
  const double phi = 30.0;
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  options.funnel = FunnelFunction::Constant(phi);
  options.smoother.duration = 30.0;
  const ReferencePlan plan = PlanReference(world, options);
  REQUIRE(plan.certificate.certified);
  const std::string path = 
      (std::filesystem::temp_directory_path() / ("safedock_closed_loop_reference_" + std::to_string(::getpid()) + ".yaml")).string();
  WriteFileAtomically(path, ReferencePlanYaml(plan, world, options));

  DockingScenario scenario;
  scenario.reference = path;  // read back through the scenario's `reference` key
  scenario.funnel.kind = FunnelSpec::Kind::kConstant;
  scenario.funnel.phi = phi;
  scenario.horizon = 35.0;     // 5 s of holding the goal after the spline's end
  scenario.log_period = 0.02;  // the dense check's step
  const auto policy = std::make_shared<UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper);
  const DockingDiagram docking = MakeDockingDiagram(scenario, policy);
  const auto& columns = DockingDiagram::LogColumns();
  const int ref0 = static_cast<int>(std::find(columns.begin(), columns.end(), "x_ref") - columns.begin());
  REQUIRE(ref0 + 9 <= static_cast<int>(columns.size()));
  const Scene& scene = world.scene();
  double worst_clearance = 1e9, worst_error = 0.0, worst_e2 = 0.0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const DockingEpisodeResult r = RunDockingEpisode(docking, seed);
    INFO("seed " << seed << ": " << r.violation_message);
    REQUIRE_FALSE(r.violated);
    CHECK(r.end_time == scenario.horizon);
    CHECK(r.max_e1_norm < 1.0);
    CHECK(r.max_e2_norm < 1.0);
    worst_e2 = std::max(worst_e2, r.max_e2_norm);
    REQUIRE(r.log.num_samples() == 1751);
    for (int i = 0; i < r.log.num_samples(); ++i) {
      const auto v = r.log.value(i);
      const Vector9d q = v.head<9>();
      const Vector9d y_ref = v.segment<9>(ref0);
      worst_error = std::max(worst_error, (q - y_ref).norm());
      worst_clearance = std::min(worst_clearance, test::CheckedPairsLowerBound(scene, world.dynamics(), q, 100));
    }
  }
  std::remove(path.c_str());
  INFO("worst |e| " << worst_error << " (funnel radius " << 1.0 / phi << "), worst |e2| " << worst_e2
                    << ", smallest independent clearance " << worst_clearance << " m");
  CHECK(worst_error < 1.0 / phi);
  // Independent lower bound on the distance (100 axis points: at most 5 mm low).
  CHECK(worst_clearance > 0.0);
}

// The clearance by every pair's distance, with the default MinWith (no pruning).
class AllPairsClearance final : public ConfigurationClearance {
 public:
  explicit AllPairsClearance(const Scene& scene) : world_(scene) {}
  Clearance Measure(const Vector9d& q) const override {
    Eigen::VectorXd d;
    world_.Distances(q, &d);
    Clearance c{INFINITY, d.minCoeff()};
    for (std::size_t p = 0; p < world_.pairs().size(); ++p) {
      if (world_.pairs()[p].obstacle >= 0) c.to_obstacles = std::min(c.to_obstacles, d[static_cast<Eigen::Index>(p)]);
    }
    return c;
  }

 private:
  CollisionWorld world_;
};

TEST_CASE("Closed loop: the pruned clearance record equals the all-pairs one, time included, 10 seeds") {
  const CollisionWorld world(DefaultDockingScene());
  ReferencePlanOptions options;
  options.funnel = FunnelFunction::Constant(30.0);
  options.smoother.duration = 30.0;
  const ReferencePlan plan = PlanReference(world, options);
  REQUIRE(plan.certificate.certified);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("safedock_closed_loop_record_" + std::to_string(::getpid()) + ".yaml")).string();
  WriteFileAtomically(path, ReferencePlanYaml(plan, world, options));
  DockingScenario scenario;
  scenario.reference = path;
  scenario.funnel.kind = FunnelSpec::Kind::kConstant;
  scenario.funnel.phi = 30.0;
  scenario.horizon = 30.0;
  const auto policy = std::make_shared<UniformRandomPolicy>(18, scenario.action_lower, scenario.action_upper);
  DockingLoopOptions pruned, all;
  pruned.clearance = LoadReferenceClearance(path);
  REQUIRE(pruned.clearance);
  all.clearance = std::make_shared<AllPairsClearance>(DefaultDockingScene());
  const DockingDiagram a = MakeDockingDiagram(scenario, policy, pruned), b = MakeDockingDiagram(scenario, policy, all);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const DockingEpisodeResult ra = RunDockingEpisode(a, seed), rb = RunDockingEpisode(b, seed);
    INFO("seed " << seed);
    REQUIRE(ra.has_clearance);
    CHECK(ra.steps == rb.steps);
    CHECK(ra.min_target_distance == rb.min_target_distance);
    CHECK(ra.min_clearance == rb.min_clearance);
    CHECK(ra.min_clearance_time == rb.min_clearance_time);
    CHECK(ra.collided == rb.collided);
    CHECK(ra.min_target_distance > 0.0);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace safedock
