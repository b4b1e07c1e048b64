// The adversaries of `safedock verify`: GreedyAdversaryPolicy and ActionSequencePolicy.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/docking/action_sequence_policy.h"
#include "safedock/systems/docking/greedy_adversary_policy.h"
#include "safedock/systems/docking/paper_reference.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {
namespace {

const double kPhi = 8.0 / M_PI;
const double kHorizon = 60.0;

// |e2(t, x)|^2 for the paper reference and the constant funnel, from FunnelController.
double E2Squared(double t, const Eigen::Matrix<double, 18, 1>& x) {
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9), u(9);
  PaperReference().Evaluate(t, y_ref, y_ref_dot, y_ref_ddot);
  const auto norms = FunnelController::Compute(kPhi, x.head<9>() - y_ref, x.tail<9>() - y_ref_dot, u);
  return norms.e2_norm * norms.e2_norm;
}

// d/dt |e2|^2 along the plant's flow under input u, by a central difference of the
// state's flow (independent of the adversary's closed form).
double E2SquaredRate(const SatelliteDynamics& plant, double t, const Eigen::Matrix<double, 18, 1>& x,
                     const Vector9d& u) {
  Eigen::Matrix<double, 18, 1> f;
  f.head<9>() = x.tail<9>();
  f.tail<9>() = plant.Acceleration(x.head<9>(), x.tail<9>(), u);
  const double h = 1e-6;
  return (E2Squared(t + h, x + h * f) - E2Squared(t - h, x - h * f)) / (2.0 * h);
}

// The adversary's observation: state, e, e_dot, t/T.
Eigen::VectorXd Observation(double t, const Eigen::Matrix<double, 18, 1>& x) {
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9), obs(37);
  PaperReference().Evaluate(t, y_ref, y_ref_dot, y_ref_ddot);
  obs << x, x.head<9>() - y_ref, x.tail<9>() - y_ref_dot, t / kHorizon;
  return obs;
}

TEST_CASE("GreedyAdversaryPolicy's action maximises d/dt |e2|^2 over all 512 vertices of the box") {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  const GreedyAdversaryPolicy greedy(FunnelFunction::Constant(kPhi), kHorizon, lower, upper);
  const SatelliteDynamics plant{SatelliteParameters{}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const double t = 7.0 + 9.0 * trial;
    Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9);
    PaperReference().Evaluate(t, y_ref, y_ref_dot, y_ref_ddot);
    Vector9d de, dv;
    for (int i = 0; i < 9; ++i) de[i] = unit(rng), dv[i] = unit(rng);
    Eigen::Matrix<double, 18, 1> x;
    x << y_ref + (0.4 / kPhi) * de.normalized(), y_ref_dot + (0.2 / kPhi) * dv.normalized();
    REQUIRE(E2Squared(t, x) < 1.0);
    Eigen::VectorXd action(9);
    greedy.Act(Observation(t, x), rng, action);
    const double chosen = E2SquaredRate(plant, t, x, action);
    double best = -INFINITY;
    for (int corner = 0; corner < 512; ++corner) {
      Vector9d u;
      for (int i = 0; i < 9; ++i) u[i] = (corner >> i) & 1 ? upper[i] : lower[i];
      best = std::max(best, E2SquaredRate(plant, t, x, u));
    }
    INFO("t = " << t << ": chosen " << chosen << ", best vertex " << best);
    CHECK(chosen >= best - 1e-6 * std::max(1.0, std::abs(best)));
    for (int i = 0; i < 9; ++i) CHECK((action[i] == lower[i] || action[i] == upper[i]));
  }
}

TEST_CASE("ActionSequencePolicy plays column round(t / period), clamped to the sequence") {
  Eigen::MatrixXd actions(9, 3);
  for (int k = 0; k < 3; ++k) actions.col(k).setConstant(k + 1.0);
  const ActionSequencePolicy policy(actions, 0.5, kHorizon);
  std::mt19937_64 rng;
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(37), a(9);
  for (const auto& [t, column] : std::vector<std::pair<double, int>>{{0.0, 0}, {0.5, 1}, {1.0 - 1e-12, 2}, {30.0, 2}}) {
    obs[36] = t / kHorizon;
    policy.Act(obs, rng, a);
    CHECK(a == actions.col(column));
  }
  CHECK_THROWS_WITH(ActionSequencePolicy(Eigen::MatrixXd::Zero(8, 2), 1.0, 60.0), Catch::Contains("expected 9 x K"));
  CHECK_THROWS_WITH(ActionSequencePolicy(Eigen::MatrixXd::Zero(9, 2), 0.0, 60.0), Catch::Contains("period = 0"));
}

}  // namespace
}  // namespace safedock
