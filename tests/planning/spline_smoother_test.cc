// SplineSmoother (Ipopt): the smoothed wall-scene path is C2, meets its boundary
// conditions and bounds, and keeps the clearance margin at dense samples, checked
// with independent distances; an infeasible duration names the failing constraint.
#include "safedock/planning/spline_smoother.h"

#include <catch2/catch.hpp>

#include <memory>

#include "safedock/planning/planning_error.h"
#include "safedock/systems/control/funnel_profile.h"
#include "tests/planning/independent_geometry.h"
#include "tests/planning/test_scenes.h"

namespace safedock {
namespace {

struct Fixture {
  Scene scene = test::WallScene();
  CollisionWorld world{scene};
  PlannedPath path;
  Fixture() {
    PlannerOptions options;
    options.clearance_margin = 0.06;  // the path keeps a bit more than the spline must
    path = ArmPathPlanner(world, options).Plan(scene.start, test::WallGoal());
  }
};

void CheckSpline(const Fixture& f, const SmootherOptions& o, const SmoothingResult& r) {
  const QuinticSpline& s = *r.spline;
  const double T = o.duration;
  REQUIRE(s.size() == 9);
  CHECK(s.start_time() == 0.0);
  CHECK(s.end_time() == Approx(T).epsilon(1e-14));
  Eigen::VectorXd y(9), yd(9), ydd(9), yl(9), ydl(9), yddl(9), yr(9), ydr(9), yddr(9);
  // Boundary conditions: start and goal, zero velocity and acceleration (exactly).
  s.Evaluate(0.0, y, yd, ydd);
  CHECK((y.tail<3>() - f.scene.start).norm() == 0.0);
  CHECK(y.head<6>() == f.scene.body_pose);
  CHECK(yd.norm() == 0.0);
  CHECK(ydd.norm() == 0.0);
  s.Evaluate(T, y, yd, ydd);
  CHECK((y.tail<3>() - test::WallGoal()).norm() < 1e-12);
  CHECK(yd.norm() == 0.0);
  CHECK(ydd.norm() == 0.0);
  // C2 at every knot: one-sided values 1e-8 s away differ by O(1e-8) (tolerances:
  // 1e-7 rad, 1e-6 rad/s, 1e-5 rad/s^2, i.e. bounded next derivative times 2e-8 s).
  for (size_t k = 1; k + 1 < s.knots().size(); ++k) {
    const double t = s.knots()[k];
    s.Evaluate(t - 1e-8, yl, ydl, yddl);
    s.Evaluate(t + 1e-8, yr, ydr, yddr);
    INFO("knot " << k << " at t = " << t);
    CHECK((yl - yr).norm() < 1e-7);
    CHECK((ydl - ydr).norm() < 1e-6);
    CHECK((yddl - yddr).norm() < 1e-5);
  }
  // Derivatives agree with central differences of the values (tolerance 1e-6).
  for (double t = 0.013; t < T; t += 0.731) {
    const double h = 1e-4;
    s.Evaluate(t + h, yr, ydr, yddr);
    s.Evaluate(t - h, yl, ydl, yddl);
    s.Evaluate(t, y, yd, ydd);
    CHECK(((yr - yl) / (2 * h) - yd).norm() < 1e-6);
    CHECK(((ydr - ydl) / (2 * h) - ydd).norm() < 1e-6);
  }
  // Bounds at dense samples (every 1 ms), exactly (no tolerance).
  double vmax = 0.0, amax = 0.0;
  for (int i = 0; i <= static_cast<int>(T * 1000); ++i) {
    s.Evaluate(std::min(T, i * 1e-3), y, yd, ydd);
    vmax = std::max(vmax, yd.tail<3>().cwiseAbs().maxCoeff());
    amax = std::max(amax, ydd.tail<3>().cwiseAbs().maxCoeff());
  }
  CHECK(vmax <= o.max_velocity);
  CHECK(amax <= o.max_acceleration);
  // Clearance >= margin at dense samples (every 10 ms), independent distances; the
  // independent lower bound is below the truth by at most 0.5 mm (1000 axis points).
  double clearance = 1e9;
  for (int i = 0; i <= static_cast<int>(T * 100); ++i) {
    s.Evaluate(std::min(T, i * 1e-2), y, yd, ydd);
    clearance = std::min(clearance, test::CheckedPairsLowerBound(f.scene, f.world.dynamics(), Vector9d(y), 1000));
  }
  INFO("dense clearance " << clearance << " m, margin " << o.clearance_margin << " m");
  CHECK(clearance >= o.clearance_margin - 5e-4);
  CHECK(r.dense_min_slack >= 0.0);
}

TEST_CASE("SplineSmoother: the smoothed wall path is C2, bounded, and clear by the margin at dense samples") {
  const Fixture f;
  SmootherOptions o;
  o.duration = 30.0;
  o.clearance_margin = 0.05;
  const SmoothingResult r = SplineSmoother(f.world, o).Smooth(f.path);
  INFO("Ipopt " << r.status << " after " << r.iterations << " iterations, objective " << r.objective);
  CHECK((r.status == "Solve_Succeeded" || r.status == "Solved_To_Acceptable_Level"));
  CheckSpline(f, o, r);
}

TEST_CASE("SplineSmoother: finite-difference clearance gradients give a valid spline too") {
  const Fixture f;
  SmootherOptions o;
  o.duration = 30.0;
  o.clearance_margin = 0.05;
  o.analytic_gradient = false;
  o.fd_step = 1e-3;
  const SmoothingResult r = SplineSmoother(f.world, o).Smooth(f.path);
  CheckSpline(f, o, r);
}

TEST_CASE("SplineSmoother: time-varying margins are met at dense samples where a constant one would not be") {
  const Fixture f;
  SmootherOptions o;
  o.duration = 30.0;
  o.clearance_margin = 0.05;
  const SmoothingResult constant = SplineSmoother(f.world, o).Smooth(f.path);
  // Where the constant-margin spline is tightest, demand 3 cm more (a tube of radius
  // 0.03 / 1.0 around that time, blended in and out over 2 s).
  const double t_tight = [&] {
    Eigen::VectorXd y(9), yd(9), ydd(9);
    double best = 1e9, at = 0.0;
    for (int i = 0; i <= 3000; ++i) {
      constant.spline->Evaluate(i * 1e-2, y, yd, ydd);
      const double c = test::CheckedPairsLowerBound(f.scene, f.world.dynamics(), Vector9d(y), 400);
      if (c < best) best = c, at = i * 1e-2;
    }
    return at;
  }();
  const auto bump = std::make_shared<const FunnelProfile>(
      std::vector<double>{t_tight - 3.0, t_tight - 1.0, t_tight + 1.0, t_tight + 3.0},
      std::vector<double>{1e6, 1.0 / 0.03, 1.0 / 0.03, 1e6});  // phi: the radius is 1/phi
  SmootherOptions tv = o;
  tv.tube_radius = [bump](double t) { return 1.0 / bump->phi(t); };
  tv.tube_gains = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(f.world.pairs().size()));
  const SplineSmoother smoother(f.world, tv);
  CHECK(smoother.MarginsAt(t_tight)[0] == Approx(0.08).epsilon(1e-12));
  CHECK(smoother.MarginsAt(t_tight - 5.0)[0] == Approx(0.05 + 1e-6).epsilon(1e-12));  // radius 1/phi = 1e-6 there
  const SmoothingResult r = smoother.Smooth(f.path);
  Eigen::VectorXd y(9), yd(9), ydd(9);
  double worst = 1e9, constant_worst = 1e9;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * 1e-2;
    const double margin = smoother.MarginsAt(t)[0];
    r.spline->Evaluate(t, y, yd, ydd);
    worst = std::min(worst, test::CheckedPairsLowerBound(f.scene, f.world.dynamics(), Vector9d(y), 1000) - margin);
    constant.spline->Evaluate(t, y, yd, ydd);
    constant_worst = std::min(constant_worst, test::CheckedPairsLowerBound(f.scene, f.world.dynamics(), Vector9d(y), 1000) - margin);
  }
  INFO("slack to the time-varying margin: " << worst << " m (the constant-margin spline's: " << constant_worst << " m)");
  CHECK(worst >= -5e-4);         // independent lower bound: at most 0.5 mm low
  CHECK(constant_worst < -0.02);  // the constant-margin spline breaks the time-varying margin
  CHECK(r.dense_min_slack >= 0.0);
  SmootherOptions bad = tv;
  bad.tube_gains = Eigen::VectorXd::Ones(2);
  CHECK_THROWS_WITH(SplineSmoother(f.world, bad), Catch::Contains("tube_gains: 2 values for"));
}

TEST_CASE("SplineSmoother: a duration too short for the bounds fails, naming the violated constraint") {
  const Fixture f;
  SmootherOptions o;
  o.duration = 3.0;  // the path is > 2 rad long: at 0.2 rad/s it needs > 10 s
  o.clearance_margin = 0.05;
  try {
    SplineSmoother(f.world, o).Smooth(f.path);
    FAIL("no error");
  } catch (const PlanningError& e) {
    CHECK(e.kind() == PlanningError::Kind::kSmoothingFailed);
    const std::string what = e.what();
    INFO(what);
    CHECK_THAT(what, Catch::Contains("smoothing failed over 3 s") && Catch::Contains("most violated constraint"));
    CHECK((what.find("velocity of") != std::string::npos || what.find("acceleration of") != std::string::npos ||
           what.find("clearance of") != std::string::npos));
  }
  SmootherOptions bad;
  bad.duration = -1.0;
  CHECK_THROWS_WITH(SplineSmoother(f.world, bad), Catch::Contains("duration = -1 must be > 0"));
}

}  // namespace
}  // namespace safedock
